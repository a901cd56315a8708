//! SVG pictures (plotters, SVG backend): a solution's routes, the cost trajectories of several
//! runs on one instance, and the per-instance gap bars of a summary. Each function returns the
//! SVG text; writing it is the caller's business.

use crate::ausc::{cap, step_curve};
use crate::error::BenchError;
use crate::record::RunRecord;
use crate::summary::Summary;
use nrr_core::{Instance, Solution};
use plotters::coord::Shift;
use plotters::prelude::*;

fn plot_err(e: impl std::fmt::Display) -> BenchError {
    BenchError::Plot(e.to_string())
}

const FONT: &str = "sans-serif";

/// The colour of the `i`-th series (routes, methods).
fn colour(i: usize) -> RGBColor {
    // Ten well-separated colours first (the "tab10" palette), then plotters' 99-colour one.
    const TAB10: [(u8, u8, u8); 10] = [
        (31, 119, 180),
        (255, 127, 14),
        (44, 160, 44),
        (214, 39, 40),
        (148, 103, 189),
        (140, 86, 75),
        (227, 119, 194),
        (127, 127, 127),
        (188, 189, 34),
        (23, 190, 207),
    ];
    match TAB10.get(i) {
        Some(&(r, g, b)) => RGBColor(r, g, b),
        None => {
            let (r, g, b) = Palette99::pick(i).rgb();
            RGBColor(r, g, b)
        }
    }
}

/// Draws the legend of the labelled series in the upper right corner.
fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
) -> Result<(), BenchError> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT, 13))
        .draw()
        .map_err(plot_err)
}

fn white_background(root: &DrawingArea<SVGBackend<'_>, Shift>) -> Result<(), BenchError> {
    root.fill(&WHITE).map_err(plot_err)
}

/// The routes of `solution` on the plane: one colour per route, customers as dots, the depot
/// as a black square. `title` goes on top (e.g. instance name and cost).
pub fn solution_svg(
    instance: &Instance,
    solution: &Solution,
    title: &str,
) -> Result<String, BenchError> {
    if !instance.has_coordinates() {
        return Err(BenchError::Invalid(format!(
            "instance {} has no coordinates to draw",
            instance.name()
        )));
    }
    let coords = instance.coords();
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in coords {
        x0 = x0.min(p.x);
        x1 = x1.max(p.x);
        y0 = y0.min(p.y);
        y1 = y1.max(p.y);
    }
    // A square window so that distances look like distances.
    let side = (x1 - x0).max(y1 - y0).max(1.0) * 1.04;
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let (xr, yr) = (
        cx - side / 2.0..cx + side / 2.0,
        cy - side / 2.0..cy + side / 2.0,
    );
    let n = instance.num_customers();
    let dot = if n > 2000 {
        1
    } else if n > 300 {
        2
    } else {
        3
    };

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 940)).into_drawing_area();
        white_background(&root)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, (FONT, 20))
            .margin(12)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .build_cartesian_2d(xr, yr)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .label_style((FONT, 12))
            .draw()
            .map_err(plot_err)?;
        let depot = instance.depot();
        for (i, route) in solution.routes().iter().enumerate() {
            let c = colour(i % 10);
            let path = std::iter::once(depot)
                .chain(route.iter().map(|&v| instance.coord(v)))
                .chain(std::iter::once(depot))
                .map(|p| (p.x, p.y));
            chart
                .draw_series(LineSeries::new(path, c.stroke_width(1)))
                .map_err(plot_err)?;
            chart
                .draw_series(route.iter().map(|&v| {
                    let p = instance.coord(v);
                    Circle::new((p.x, p.y), dot, c.filled())
                }))
                .map_err(plot_err)?;
        }
        chart
            .draw_series(std::iter::once(
                EmptyElement::at((depot.x, depot.y))
                    + Rectangle::new([(-6, -6), (6, 6)], BLACK.filled()),
            ))
            .map_err(plot_err)?
            .label("depot")
            .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 10, y + 5)], BLACK.filled()));
        draw_legend(&mut chart)?;
        root.present().map_err(plot_err)?;
    }
    Ok(svg)
}

/// The best-cost trajectories of `runs` (all of one instance) over time on a log-scaled axis,
/// as steps, with the AUSC cap (1.1 × savings cost, dashed) and the BKS (dotted) when known.
/// One colour per method (in order of first appearance), one line per seed.
pub fn trajectories_svg(runs: &[RunRecord], title: &str) -> Result<String, BenchError> {
    let Some(first) = runs.first() else {
        return Err(BenchError::Invalid("no runs to draw".into()));
    };
    let cap_cost = cap(first.savings_cost);
    let bks = runs.iter().find_map(|r| r.bks);
    let budget = runs.iter().map(|r| r.budget_s).fold(0.0, f64::max);
    let first_time = runs
        .iter()
        .filter_map(|r| r.trajectory.first().map(|p| p.seconds))
        .filter(|&t| t > 0.0)
        .fold(f64::INFINITY, f64::min);
    let t_min = if first_time.is_finite() {
        (first_time / 2.0).max(1e-4)
    } else {
        1e-3
    };
    let t_max = budget.max(t_min * 10.0);
    let mut lo = f64::INFINITY;
    let mut hi = cap_cost;
    for r in runs {
        for p in &r.trajectory {
            lo = lo.min(p.best_cost);
            hi = hi.max(p.best_cost);
        }
    }
    if let Some(b) = bks {
        lo = lo.min(b);
    }
    if !lo.is_finite() {
        lo = cap_cost * 0.9;
    }
    let pad = ((hi - lo) * 0.04).max(hi.abs() * 1e-4).max(1e-9);
    let (lo, hi) = (lo - pad, hi + pad);

    let mut methods: Vec<&str> = Vec::new();
    for r in runs {
        if !methods.contains(&r.method.as_str()) {
            methods.push(&r.method);
        }
    }

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1000, 620)).into_drawing_area();
        white_background(&root)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, (FONT, 20))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d((t_min..t_max).log_scale(), lo..hi)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc("seconds (log scale)")
            .y_desc("best cost")
            .label_style((FONT, 12))
            .x_label_formatter(&|v| format!("{v}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .draw()
            .map_err(plot_err)?;

        chart
            .draw_series(DashedLineSeries::new(
                [(t_min, cap_cost), (t_max, cap_cost)],
                8,
                5,
                BLACK.stroke_width(1),
            ))
            .map_err(plot_err)?
            .label(format!("1.1 × savings ({cap_cost:.0})"))
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        if let Some(b) = bks {
            let grey = RGBColor(110, 110, 110);
            chart
                .draw_series(DashedLineSeries::new(
                    [(t_min, b), (t_max, b)],
                    2,
                    3,
                    grey.stroke_width(1),
                ))
                .map_err(plot_err)?
                .label(format!("BKS ({b})"))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey));
        }

        let mut labelled = vec![false; methods.len()];
        for r in runs {
            let m = methods.iter().position(|&m| m == r.method).expect("listed");
            let c = colour(m);
            // The steps without a cap: from the first solution to the budget.
            let curve: Vec<(f64, f64)> = step_curve(&r.trajectory, f64::INFINITY, r.budget_s)
                .into_iter()
                .filter(|p| p.1.is_finite())
                .map(|(t, cost)| (t.max(t_min), cost))
                .collect();
            let series = chart
                .draw_series(LineSeries::new(curve, c.stroke_width(2)))
                .map_err(plot_err)?;
            if !labelled[m] {
                labelled[m] = true;
                let seeds: Vec<String> = runs
                    .iter()
                    .filter(|x| x.method == r.method)
                    .map(|x| x.seed.to_string())
                    .collect();
                series
                    .label(format!("{} (seeds {})", r.method, seeds.join(", ")))
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                    });
            }
        }
        draw_legend(&mut chart)?;
        root.present().map_err(plot_err)?;
    }
    Ok(svg)
}

/// Bars of the mean gap (%) of each method on each instance of `summary`, grouped by
/// instance (ordered by data set, then size).
pub fn gaps_svg(summary: &Summary, title: &str) -> Result<String, BenchError> {
    let instances = &summary.instances;
    if instances.is_empty() || summary.methods.is_empty() {
        return Err(BenchError::Invalid(
            "the summary has no runs to draw".into(),
        ));
    }
    let (k, m) = (instances.len(), summary.methods.len());
    let mut lo: f64 = 0.0;
    let mut hi: f64 = 0.0;
    for inst in instances {
        for s in &inst.methods {
            lo = lo.min(s.gap_percent.mean);
            hi = hi.max(s.gap_percent.mean);
        }
    }
    // Head room for the legend and the value labels.
    let pad = ((hi - lo) * 0.05).max(0.05);
    let (lo, hi) = (
        if lo < 0.0 { lo - pad } else { 0.0 },
        hi + ((hi - lo) * 0.2).max(0.2),
    );
    let value_labels = k * m <= 48;
    let width = (160 + k * (m * 14 + 12)).clamp(700, 4000) as u32;
    let labels: Vec<String> = instances
        .iter()
        .map(|i| {
            let star = if i.reference_is_bks { "" } else { "*" };
            format!("{}{star}", i.instance)
        })
        .collect();
    let rotate = k > 6;

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, 560)).into_drawing_area();
        white_background(&root)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, (FONT, 20))
            .margin(12)
            .x_label_area_size(if rotate { 130 } else { 40 })
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..k as f64, lo..hi)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(0)
            .y_desc("gap % (mean over seeds)")
            .y_label_style((FONT, 12))
            .draw()
            .map_err(plot_err)?;
        // Instance names under the bar groups (the axis' own labels would not sit at the
        // group centres).
        for (i, label) in labels.iter().enumerate() {
            let (px, py) = chart.backend_coord(&(i as f64 + 0.5, lo));
            let text = if rotate {
                Text::new(
                    label.clone(),
                    (px - 6, py + 8),
                    (FONT, 12).into_font().transform(FontTransform::Rotate90),
                )
            } else {
                Text::new(
                    label.clone(),
                    (px - (label.len() as i32 * 3), py + 8),
                    (FONT, 12).into_font(),
                )
            };
            root.draw(&text).map_err(plot_err)?;
        }
        let slot = 0.8 / m as f64;
        for (j, method) in summary.methods.iter().enumerate() {
            let c = colour(j);
            let bars: Vec<Rectangle<(f64, f64)>> = instances
                .iter()
                .enumerate()
                .filter_map(|(i, inst)| {
                    let s = inst.methods.iter().find(|s| &s.method == method)?;
                    let x = i as f64 + 0.1 + j as f64 * slot;
                    Some(Rectangle::new(
                        [(x, 0.0), (x + slot * 0.92, s.gap_percent.mean)],
                        c.filled(),
                    ))
                })
                .collect();
            chart
                .draw_series(bars)
                .map_err(plot_err)?
                .label(method.clone())
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], c.filled()));
            if value_labels {
                let texts: Vec<_> = instances
                    .iter()
                    .enumerate()
                    .filter_map(|(i, inst)| {
                        let s = inst.methods.iter().find(|s| &s.method == method)?;
                        let g = s.gap_percent.mean;
                        let x = i as f64 + 0.1 + (j as f64 + 0.46) * slot;
                        let text = format!("{g:.2}");
                        let dy = if g < 0.0 { 4 } else { -14 };
                        Some(
                            EmptyElement::at((x, g))
                                + Text::new(
                                    text.clone(),
                                    (-(text.len() as i32) * 3, dy),
                                    (FONT, 11),
                                ),
                        )
                    })
                    .collect();
                chart.draw_series(texts).map_err(plot_err)?;
            }
        }
        draw_legend(&mut chart)?;
        root.present().map_err(plot_err)?;
    }
    Ok(svg)
}
