//! Compiles the C shim for the FMI logger callback (C-variadic, so not writable in stable Rust).

fn main() {
    println!("cargo:rerun-if-changed=csrc/logger.c");
    cc::Build::new()
        .file("csrc/logger.c")
        .warnings(true)
        .extra_warnings(true)
        .compile("qcar_logger");
}
