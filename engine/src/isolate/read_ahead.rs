//! The outputs a participant reads right after a step, read by the host with the step itself
//! and kept by the parent, so that those reads cost no exchange of their own.

use std::sync::atomic::{AtomicU64, Ordering};

use super::channel::CAPACITY;

/// The outputs the parent reads right after a step, read by the child with the step itself:
/// a coupled step reads a participant's outputs just after its step (to hand them on), and
/// without this each read is one more exchange between the processes. What to read is learned:
/// the references read after one step, before any set, are asked for with the next. A value
/// is served only while nothing could have changed it since the step: any set, restore,
/// initialization or termination forgets them. A communication point does not: the child
/// hosts an FMU, whose outputs only sets and steps change (it keeps its own clock).
#[derive(Debug, Default)]
pub struct ReadAhead {
    /// The references asked for with the last step, in the order of `values`.
    follow: Vec<u32>,
    /// Their values (bits) as the child read them after the step, while `fresh`.
    values: Vec<u64>,
    fresh: bool,
    /// References read since the last step and before any set: what to ask for next time.
    read: Vec<u32>,
    /// Whether reads now are still "right after the step".
    after_step: bool,
}

/// The most references searched one by one for a read that is not the whole set asked for.
const SEARCH_MAX: usize = 64;

impl ReadAhead {
    /// What to ask for with the step about to be made (what was read after the last one); the
    /// values held so far are forgotten.
    pub fn next_step(&mut self) -> &[u32] {
        self.forget();
        self.follow = std::mem::take(&mut self.read);
        &self.follow
    }

    /// The step completed; `values` holds what the child read with it (None: it read nothing).
    pub fn stepped(&mut self, values: Option<&[AtomicU64]>) {
        self.after_step = true;
        self.read.clear();
        if let Some(slots) = values {
            self.values.clear();
            self.values.extend(
                slots[..self.follow.len()]
                    .iter()
                    .map(|s| s.load(Ordering::Relaxed)),
            );
            self.fresh = true;
        }
    }

    /// Something may have changed the outputs: nothing held is served any more.
    pub fn forget(&mut self) {
        self.fresh = false;
        self.after_step = false;
    }

    /// Serves a read from the values held, if they are fresh and hold every reference.
    pub fn serve(&mut self, refs: &[u32], values: &mut [f64]) -> bool {
        if !self.fresh || refs.len() != values.len() {
            return false;
        }
        if refs == self.follow.as_slice() {
            for (value, bits) in values.iter_mut().zip(&self.values) {
                *value = f64::from_bits(*bits);
            }
        } else {
            if self.follow.len() > SEARCH_MAX {
                return false;
            }
            let find = |r: &u32| self.follow.iter().position(|f| f == r);
            if refs.iter().any(|r| find(r).is_none()) {
                return false;
            }
            for (value, r) in values.iter_mut().zip(refs) {
                if let Some(i) = find(r) {
                    *value = f64::from_bits(self.values[i]);
                }
            }
        }
        self.learn(refs);
        true
    }

    /// Remembers the references of a read made right after the step, to ask for next time.
    pub fn learn(&mut self, refs: &[u32]) {
        if !self.after_step {
            return;
        }
        if self.read.is_empty() {
            self.read.extend(refs.iter().take(CAPACITY));
        } else if self.read.len() + refs.len() <= SEARCH_MAX {
            for r in refs {
                if !self.read.contains(r) {
                    self.read.push(*r);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The value slots of a child that read `values` after the step.
    fn slots(values: &[f64]) -> Vec<AtomicU64> {
        values.iter().map(|v| AtomicU64::new(v.to_bits())).collect()
    }

    /// A read-ahead that has learned to follow `refs` and holds `values` read with the step.
    fn after_a_step(refs: &[u32], values: &[f64]) -> ReadAhead {
        let mut ahead = ReadAhead::default();
        assert!(
            ahead.next_step().is_empty(),
            "nothing is asked before a read"
        );
        ahead.stepped(None);
        ahead.learn(refs);
        assert_eq!(ahead.next_step(), refs);
        ahead.stepped(Some(&slots(values)));
        ahead
    }

    #[test]
    fn the_reads_after_one_step_are_asked_for_with_the_next_and_served() {
        let mut ahead = after_a_step(&[4, 0, 7], &[1.5, -2.0, 3.25]);
        let mut got = [0.0; 3];
        assert!(ahead.serve(&[4, 0, 7], &mut got));
        assert_eq!(got, [1.5, -2.0, 3.25]);
        // A part of them, in any order, as well; and they are asked for again.
        let mut part = [0.0; 2];
        assert!(ahead.serve(&[7, 4], &mut part));
        assert_eq!(part, [3.25, 1.5]);
        assert_eq!(ahead.next_step(), [4, 0, 7]);
    }

    #[test]
    fn a_reference_not_read_with_the_step_is_not_served() {
        let mut ahead = after_a_step(&[4, 0], &[1.0, 2.0]);
        let mut got = [0.0; 2];
        assert!(!ahead.serve(&[4, 9], &mut got));
    }

    #[test]
    fn a_set_or_the_next_step_forgets_the_values() {
        let mut ahead = after_a_step(&[1, 2], &[1.0, 2.0]);
        ahead.forget();
        let mut got = [0.0; 2];
        assert!(!ahead.serve(&[1, 2], &mut got), "after a set");
        // A read after the set is not one to follow: the next step asks for nothing.
        ahead.learn(&[1, 2]);
        assert!(ahead.next_step().is_empty());

        let mut ahead = after_a_step(&[1, 2], &[1.0, 2.0]);
        ahead.next_step();
        assert!(!ahead.serve(&[1, 2], &mut got), "during the next step");
    }

    #[test]
    fn a_step_whose_read_failed_serves_nothing_but_keeps_learning() {
        let mut ahead = after_a_step(&[1], &[1.0]);
        ahead.next_step();
        ahead.stepped(None);
        let mut got = [0.0];
        assert!(!ahead.serve(&[1], &mut got));
        ahead.learn(&[1]);
        assert_eq!(ahead.next_step(), [1]);
    }

    #[test]
    fn reads_after_a_step_are_followed_together_once_each() {
        let mut ahead = ReadAhead::default();
        ahead.next_step();
        ahead.stepped(None);
        ahead.learn(&[3, 1]);
        ahead.learn(&[1, 5]);
        assert_eq!(ahead.next_step(), [3, 1, 5]);
    }
}
