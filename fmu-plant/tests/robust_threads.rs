//! 64 QuarterCar instances stepped from 2 threads: bit-identical to running them one by one.

use fmu_plant::QuarterCar;

#[test]
fn sixty_four_instances_on_two_threads_match_sequential_runs_bit_for_bit() {
    let (sequential, threaded) =
        fmi_export::testkit::threads::sequential_and_threaded::<QuarterCar>(64, 60);
    assert_eq!(sequential.len(), 64);
    assert!(sequential.iter().all(|bits| bits.len() > 60));
    assert!(
        sequential.windows(2).any(|w| w[0] != w[1]),
        "the instances differ from each other"
    );
    for (n, (a, b)) in sequential.iter().zip(&threaded).enumerate() {
        assert!(a == b, "instance {n} differs when run on a thread");
    }
}
