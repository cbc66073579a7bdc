//! What the criterion benches share: short runs that still give a stable median here.

use std::time::Duration;

use criterion::Criterion;

/// Half a second of warm-up, 2 s of measurement, 20 samples.
pub fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(20)
}
