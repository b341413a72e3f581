//! What `render`'s `--timings` and `--bench` measure with, on either
//! backend.

use std::time::Instant;

/// Stage timings for `--timings`.
pub(super) struct Stopwatch {
    on: bool,
    last: Instant,
}

impl Stopwatch {
    pub(super) fn new(on: bool) -> Self {
        Stopwatch { on, last: Instant::now() }
    }

    pub(super) fn lap(&mut self, stage: &str) {
        if self.on {
            eprintln!("lumina: {stage}: {:.1} ms", self.last.elapsed().as_secs_f64() * 1000.0);
        }
        self.last = Instant::now();
    }
}

/// The median of `ms` (not empty), sorting it.
pub(super) fn median(ms: &mut [f64]) -> f64 {
    ms.sort_by(f64::total_cmp);
    let n = ms.len();
    if n % 2 == 1 { ms[n / 2] } else { (ms[n / 2 - 1] + ms[n / 2]) / 2.0 }
}
