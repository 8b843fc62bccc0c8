//! Charts of a bounded size: a series of many points (an assessed state of 1e6 particles) is
//! drawn from at most about [`MAX_POINTS`] of them, chosen so that what the eye sees stays.
//!
//! When a series has more than [`MAX_POINTS`] plottable points, each of its runs (the lines
//! between breaks) is cut into bins of `k` consecutive points, `k` the same for the whole
//! series and the smallest that leaves at most `MAX_POINTS / 2` bins, and each bin keeps its
//! lowest and its highest point, in their order along the run, as well as the run's first and
//! last points. A spike of a single point is its bin's extreme and is kept; the run's extent in
//! `x` is unchanged. A series of at most `MAX_POINTS` points is drawn from every point, so a
//! chart of the committed reports (whose longest series holds 1 201 points) is unchanged.

/// The most plottable points of a series drawn without decimation (4 000: over 3 times the
/// longest series the committed reports chart, 1 201 points, and 5 a pixel of an 800-pixel-wide
/// chart). A decimated series keeps at most `MAX_POINTS + 4` points per run, so a chart of
/// markers stays under about 0.5 MB (20 000 markers made about 1.8 MB).
pub const MAX_POINTS: usize = 4_000;

/// `runs` (a series' runs of plottable points in plot space) with at most about
/// [`MAX_POINTS`] points in all (see the module documentation); unchanged when they hold no
/// more.
pub fn decimate(runs: Vec<Vec<(f64, f64)>>) -> Vec<Vec<(f64, f64)>> {
    let total: usize = runs.iter().map(Vec::len).sum();
    if total <= MAX_POINTS {
        return runs;
    }
    let bin = total.div_ceil(MAX_POINTS / 2);
    runs.into_iter().map(|run| extremes(&run, bin)).collect()
}

/// The first and last points of `run` and the lowest and highest of each bin of `bin`
/// consecutive points, in their order along the run.
fn extremes(run: &[(f64, f64)], bin: usize) -> Vec<(f64, f64)> {
    let mut keep = vec![0];
    for (b, chunk) in run.chunks(bin).enumerate() {
        let by_y = |a: &(usize, &(f64, f64)), c: &(usize, &(f64, f64))| a.1.1.total_cmp(&c.1.1);
        let lo = chunk.iter().enumerate().min_by(by_y).map_or(0, |(i, _)| i);
        let hi = chunk.iter().enumerate().max_by(by_y).map_or(0, |(i, _)| i);
        keep.extend([lo.min(hi), lo.max(hi)].map(|i| b * bin + i));
    }
    keep.push(run.len() - 1);
    keep.dedup();
    keep.into_iter().map(|i| run[i]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(n: usize) -> Vec<(f64, f64)> {
        (0..n)
            .map(|i| (i as f64, (i as f64 * 1e-3).sin()))
            .collect()
    }

    #[test]
    fn a_series_up_to_the_cap_is_unchanged() {
        let runs = vec![line(MAX_POINTS - 10), line(10)];
        assert_eq!(decimate(runs.clone()), runs);
    }

    #[test]
    fn a_long_series_keeps_its_ends_and_a_one_point_spike() {
        let mut run = line(1_000_000);
        run[654_321].1 = 50.0;
        run[123_457].1 = -50.0;
        let kept = decimate(vec![run.clone()]);
        let kept = &kept[0];
        assert!(kept.len() <= MAX_POINTS + 4, "{}", kept.len());
        assert!(kept.len() > MAX_POINTS / 2, "{}", kept.len());
        assert_eq!(kept.first(), run.first());
        assert_eq!(kept.last(), run.last());
        assert!(kept.contains(&run[654_321]) && kept.contains(&run[123_457]));
        // in order along the run
        assert!(kept.windows(2).all(|w| w[0].0 < w[1].0));
    }

    /// The pixel `y` of every vertex of the SVG's longest polyline (the series; the grid's
    /// lines are polylines of two points).
    fn vertex_heights(svg: &str) -> Vec<f64> {
        let longest = svg
            .split("points=\"")
            .skip(1)
            .map(|rest| rest.split('"').next().unwrap())
            .max_by_key(|points| points.len())
            .unwrap();
        longest
            .split_whitespace()
            .map(|xy| xy.split(',').nth(1).unwrap().parse().unwrap())
            .collect()
    }

    #[test]
    fn a_chart_of_a_million_points_is_small_and_shows_a_one_point_spike() {
        use super::super::{Chart, Series, SeriesStyle, render_svg};
        let n = 1_000_000;
        let x: Vec<f64> = (0..n).map(|i| i as f64 / n as f64).collect();
        let mut y: Vec<f64> = x.iter().map(|x| (40.0 * x).sin()).collect();
        y[654_321] = 50.0;
        let chart = Chart {
            series: vec![Series {
                label: "state".into(),
                x,
                y,
                style: SeriesStyle::Line,
            }],
            ..Chart::default()
        };
        let svg = render_svg(&chart).unwrap();
        // undecimated, the polyline alone held a million vertices (about 8 MB)
        assert!(svg.len() < 400_000, "{} bytes", svg.len());
        let h = vertex_heights(&svg);
        assert!(
            h.len() > MAX_POINTS / 2 && h.len() <= MAX_POINTS + 4,
            "{}",
            h.len()
        );
        // the spike stretches the axis to 50: it alone lies in the upper half of the plot,
        // the sine (within [-1, 1]) in a thin strip at the bottom
        let (top, bottom) = h
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
        let upper = h.iter().filter(|&&v| v < 0.5 * (top + bottom)).count();
        assert_eq!(upper, 1, "vertices in the upper half: {upper}");
    }
}
