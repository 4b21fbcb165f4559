//! How far the cleaning is: the clean-cell count of every time unit, the coverage milestones and the
//! time to clean. Milestones compare whole numbers (`clean * 100 >= pct * cleanable`), so that a
//! recomputation from the run directory agrees without floating-point doubt.

use crate::metrics::MILESTONES_PERCENT;

#[derive(Clone, Debug)]
pub struct Progress {
    total: usize,
    /// Clean cleanable cells at each time unit from 0.
    clean_counts: Vec<u32>,
    milestones: [Option<u64>; 4],
    next_milestone: usize,
    time_to_clean: Option<u64>,
}

impl Progress {
    /// The progress at `t = 0`, with `clean` of `total` cleanable cells already clean (and `hidden` dirty
    /// ones under clutter).
    pub fn new(total: usize, clean: usize, hidden: usize) -> Progress {
        let mut p = Progress {
            total,
            clean_counts: Vec::new(),
            milestones: [None; 4],
            next_milestone: 0,
            time_to_clean: None,
        };
        p.record(0, clean, hidden);
        p
    }

    /// Record the clean-cell count at the end of time unit `t`, with `hidden` dirty cells under clutter:
    /// the run is complete when every cleanable cell is clean or hidden (WORLDS.md).
    pub fn record(&mut self, t: u64, clean: usize, hidden: usize) {
        self.clean_counts.push(clean as u32);
        while self.next_milestone < MILESTONES_PERCENT.len()
            && clean * 100 >= MILESTONES_PERCENT[self.next_milestone] * self.total
        {
            self.milestones[self.next_milestone] = Some(t);
            self.next_milestone += 1;
        }
        if clean + hidden == self.total && self.time_to_clean.is_none() {
            self.time_to_clean = Some(t);
        }
    }

    pub fn time_to_clean(&self) -> Option<u64> {
        self.time_to_clean
    }

    pub fn milestones(&self) -> [Option<u64>; 4] {
        self.milestones
    }

    pub fn into_counts(self) -> Vec<u32> {
        self.clean_counts
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn milestones_are_the_first_time_each_share_is_reached() {
        let mut p = Progress::new(100, 0, 0);
        for (t, c) in [(1, 50), (2, 90), (3, 94), (4, 99), (5, 100)] {
            p.record(t, c, 0);
        }
        assert_eq!(p.milestones(), [Some(2), Some(4), Some(4), Some(5)]);
        assert_eq!(p.time_to_clean(), Some(5));
        assert_eq!(p.into_counts(), vec![0, 50, 90, 94, 99, 100]);
        let empty = Progress::new(0, 0, 0);
        assert_eq!(
            empty.time_to_clean(),
            Some(0),
            "a room with nothing to clean is clean at 0"
        );
    }

    #[test]
    fn dirt_under_clutter_completes_the_run_but_not_the_coverage() {
        let mut p = Progress::new(100, 0, 0);
        p.record(1, 96, 4);
        assert_eq!(p.time_to_clean(), Some(1), "the rest is under clutter");
        assert_eq!(p.milestones(), [Some(1), Some(1), None, None]);
    }
}
