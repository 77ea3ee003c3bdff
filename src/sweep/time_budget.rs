//! `ftma sweep run --time-budget`: stop a sweep cleanly before a scheduler's time limit, the
//! way a SIGTERM does (in-progress state saved, exit 75, a rerun continues). Durations are
//! `90s`, `45m`, `2h`, `1h30m`, `1d12h` (units s, m, h, d, combinable) or SLURM's clock forms
//! `MM:SS`, `HH:MM:SS`, `D-HH[:MM[:SS]]`. A bare number is refused: SLURM reads it as
//! minutes and most tools as seconds.

use crate::error::Error;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// Parses a duration (see the module docs); the error names the flag and the forms.
pub fn parse(text: &str) -> Result<Duration, Error> {
    let t = text.trim();
    let bad =
        |why: &str| Error::Usage(format!("--time-budget '{text}': {why} (forms: 90s, 45m, 2h, 1h30m, 1d12h, MM:SS, HH:MM:SS, D-HH:MM:SS)"));
    if t.is_empty() {
        return Err(bad("empty"));
    }
    let secs = if t.contains(':') || t.contains('-') {
        clock(t).ok_or_else(|| bad("not a clock time"))?
    } else if t.chars().all(|c| c.is_ascii_digit() || c == '.') {
        return Err(bad("give a unit"));
    } else {
        units(t).ok_or_else(|| bad("not a duration"))?
    };
    if !(secs > 0.0 && secs.is_finite()) {
        return Err(bad("must be more than zero"));
    }
    Duration::try_from_secs_f64(secs).map_err(|_| bad("longer than a duration can hold"))
}

/// `1h30m`-style: numbers each followed by one of s, m, h, d.
fn units(t: &str) -> Option<f64> {
    let mut total = 0.0;
    let mut number = String::new();
    for c in t.chars() {
        if c.is_ascii_digit() || c == '.' {
            number.push(c);
            continue;
        }
        let scale = match c {
            's' => 1.0,
            'm' => 60.0,
            'h' => 3600.0,
            'd' => 86_400.0,
            _ => return None,
        };
        total += number.parse::<f64>().ok()? * scale;
        number.clear();
    }
    number.is_empty().then_some(total)
}

/// SLURM's clock forms: `MM:SS`, `HH:MM:SS`, `D-HH`, `D-HH:MM`, `D-HH:MM:SS`.
fn clock(t: &str) -> Option<f64> {
    let num = |s: &str| -> Option<f64> { (!s.is_empty() && s.chars().all(|c| c.is_ascii_digit())).then(|| s.parse().ok()).flatten() };
    let (days, rest) = match t.split_once('-') {
        Some((d, r)) => (num(d)?, Some(r)),
        None => (0.0, None),
    };
    let fields: Vec<f64> = rest.unwrap_or(t).split(':').map(num).collect::<Option<_>>()?;
    let (h, m, s) = match (rest.is_some(), fields.as_slice()) {
        (false, [m, s]) => (0.0, *m, *s),
        (_, [h, m, s]) => (*h, *m, *s),
        (true, [h]) => (*h, 0.0, 0.0),
        (true, [h, m]) => (*h, *m, 0.0),
        _ => return None,
    };
    Some(days * 86_400.0 + h * 3600.0 + m * 60.0 + s)
}

/// Sets `stop` once `budget` has passed (unless it is set already), saying so on stderr
/// (also under `--quiet`: it is why the run stops). The thread lives until then or until the
/// process ends.
pub fn arm(budget: Duration, stop: Arc<AtomicBool>) {
    std::thread::spawn(move || {
        std::thread::sleep(budget);
        if !stop.swap(true, Ordering::SeqCst) {
            crate::log::warn(format!("time budget of {:.0} s reached: stopping after the current trial", budget.as_secs_f64()));
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn secs(t: &str) -> f64 {
        parse(t).unwrap().as_secs_f64()
    }

    #[test]
    fn durations_in_units_and_clock_forms() {
        assert_eq!(secs("90s"), 90.0);
        assert_eq!(secs("45m"), 2700.0);
        assert_eq!(secs("1h30m"), 5400.0);
        assert_eq!(secs("1d12h"), 129_600.0);
        assert_eq!(secs("0.5h"), 1800.0);
        assert_eq!(secs("05:30"), 330.0);
        assert_eq!(secs("02:00:10"), 7210.0);
        assert_eq!(secs("1-12"), 129_600.0);
        assert_eq!(secs("1-00:30"), 88_200.0);
        assert_eq!(secs("2-01:02:03"), 176_523.0);
    }

    #[test]
    fn bad_durations_are_errors_naming_the_flag() {
        for t in ["", "3600", "1x", "h", "1:2:3:4", "0s", "-5m", "1-2-3", "12:"] {
            let e = parse(t).unwrap_err().to_string();
            assert!(e.contains("--time-budget"), "{t}: {e}");
        }
        assert!(parse("3600").unwrap_err().to_string().contains("give a unit"));
    }

    #[test]
    fn arming_sets_the_stop_flag_after_the_budget() {
        let stop = Arc::new(AtomicBool::new(false));
        arm(Duration::from_millis(20), stop.clone());
        let t0 = std::time::Instant::now();
        while !stop.load(Ordering::SeqCst) {
            assert!(t0.elapsed() < Duration::from_secs(10), "the budget never fired");
            std::thread::sleep(Duration::from_millis(5));
        }
        assert!(t0.elapsed() >= Duration::from_millis(15));
    }
}
