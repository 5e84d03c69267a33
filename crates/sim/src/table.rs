//! Plain-text tables of run summaries.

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
