//! The 20 cases of the sweep benches: a short paper-free run (40 links, its
//! 30 s in frames of 0.05 s) under harmonic forcing of 20 amplitudes.

/// The 20 cases: every setting of one case written out, as `--set` gives them.
pub fn cases() -> Vec<(usize, Vec<(String, String)>)> {
    (1..=20)
        .map(|k| {
            let forcing = format!(
                "{{ kind = \"harmonic\", amplitude = {}, omega = 0.6, phase = 0.0 }}",
                1000 * k
            );
            let settings = [
                ("cable.links", "40".to_string()),
                ("simulation.duration", "30.0".to_string()),
                ("simulation.frame_dt", "0.05".to_string()),
                ("platform.forcing", forcing),
            ];
            (
                k - 1,
                settings
                    .into_iter()
                    .map(|(key, v)| (key.to_string(), v))
                    .collect(),
            )
        })
        .collect()
}
