//! Plain-text tables of run summaries and loop analyses.

use std::fmt::Write;

use orbhls_sim::analysis::LoopAnalysis;
use orbhls_sim::metrics::Summary;

/// The rows shown: label, unit, value.
fn rows(s: &Summary) -> Vec<(&'static str, String)> {
    let f = |x: f64| format!("{x:.3e}");
    let first = s
        .contact
        .first_s
        .map(|t| format!("{t:.3}"))
        .unwrap_or_else(|| "-".into());
    let mut r = vec![
        (
            "momentum drift before contact, linear (N s)",
            f(s.momentum_drift_free.linear),
        ),
        (
            "momentum drift before contact, angular (N m s)",
            f(s.momentum_drift_free.angular),
        ),
    ];
    if let Some(d) = s.facility_momentum_drift_free {
        r.push(("measured momentum drift, linear (N s)", f(d.linear)));
        r.push(("measured momentum drift, angular (N m s)", f(d.angular)));
    }
    r.extend([
        (
            "tracking before contact, q (rad)",
            f(s.tracking_error.q_max),
        ),
        (
            "tracking before contact, base position (m)",
            f(s.tracking_error.base_position_max),
        ),
        (
            "tracking before contact, base rotation (rad)",
            f(s.tracking_error.base_rotation_max),
        ),
        (
            "tracking before contact, base twist",
            f(s.tracking_error.base_twist_max),
        ),
        (
            "tracking whole run, base position (m)",
            f(s.tracking_error_total.base_position_max),
        ),
        ("first contact (s)", first),
        (
            "contact duration (s)",
            format!("{:.3}", s.contact.duration_s),
        ),
        ("contact onsets", s.contact.count.to_string()),
        (
            "momentum gain in contact, linear (N s)",
            f(s.contact.momentum_gain.linear),
        ),
        (
            "momentum gain in contact, angular (N m s)",
            f(s.contact.momentum_gain.angular),
        ),
        (
            "reference momentum gain, linear (N s)",
            f(s.reference.contact.momentum_gain.linear),
        ),
        (
            "HLS step median (us)",
            format!("{:.1}", s.timing.step_median_us),
        ),
        ("HLS step max (us)", format!("{:.1}", s.timing.step_max_us)),
        (
            "torque-saturated periods",
            s.limits.torque_saturated_steps.to_string(),
        ),
        (
            "vehicle-limited periods",
            s.limits.vehicle_limited_steps.to_string(),
        ),
        ("wall time (s)", format!("{:.2}", s.wall_time_s)),
    ]);
    r
}

/// One column per summary, one row per metric.
pub fn compare(summaries: &[Summary]) -> String {
    let Some(first) = summaries.first() else {
        return String::new();
    };
    let table: Vec<Vec<(&str, String)>> = summaries.iter().map(rows).collect();
    let width = table[0].iter().map(|(l, _)| l.len()).max().unwrap_or(0);
    let mut out = format!(
        "scenario {}: {} steps of {} s, seed {}\n",
        first.scenario, first.steps, first.dt, first.seed
    );
    out += &format!("{:width$}", "");
    for s in summaries {
        out += &format!("  {:>11}", s.method);
    }
    out.push('\n');
    for (i, (label, _)) in table[0].iter().enumerate() {
        out += &format!("{label:width$}");
        for col in &table {
            let v = col.get(i).map(|(_, v)| v.as_str()).unwrap_or("");
            out += &format!("  {v:>11}");
        }
        out.push('\n');
    }
    out
}

/// The table of one run.
pub fn single(s: &Summary) -> String {
    compare(std::slice::from_ref(s))
}

/// One line per total loop delay: spectral radius, the dominant and the fastest mode; then
/// the first unstable delay.
pub fn analysis(a: &LoopAnalysis) -> String {
    let mut out = String::new();
    let ms = |d: usize| d as f64 * a.dt * 1e3;
    let hz: Vec<String> = a.orbital_hz.iter().map(|f| format!("{f:.2}")).collect();
    let _ = writeln!(
        out,
        "{}: the fixed-base M1 loop at rest, linearized",
        a.scenario
    );
    let rates: Vec<String> = a
        .orbital_damping_rates
        .iter()
        .map(|r| format!("{r:.1}"))
        .collect();
    let _ = writeln!(out, "free orbital arm under the PD (Hz): {}", hz.join(" "));
    let _ = writeln!(out, "its velocity-loop rates (1/s): {}", rates.join(" "));
    let _ = writeln!(
        out,
        "{:>5} {:>8} {:>10} {:>12} {:>12} {:>10}",
        "delay", "ms", "radius", "dominant Hz", "fast |z|", "fast Hz"
    );
    for r in &a.rows {
        let _ = writeln!(
            out,
            "{:>5} {:>8.1} {:>10.5} {:>12.2} {:>12.5} {:>10.2}{}",
            r.total_delay,
            ms(r.total_delay),
            r.spectral_radius,
            r.dominant_hz,
            r.fast_mode_modulus,
            r.fast_mode_hz,
            if r.spectral_radius > 1.0 {
                "  unstable"
            } else {
                ""
            }
        );
    }
    let _ = match a.first_unstable_delay {
        Some(d) => writeln!(
            out,
            "first unstable total loop delay: {d} periods ({:.1} ms)",
            ms(d)
        ),
        None => writeln!(out, "stable over the whole range"),
    };
    out
}
