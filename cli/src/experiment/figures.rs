//! The study's figures, as PNG and SVG: the dispersion plot of the paper's Fig. 2 and, per
//! object, the positions of the learned grasps in two projections with the demonstrations.
//!
//! Text is drawn with DejaVu Sans embedded in the program (plotters' `ab_glyph` feature), so no
//! system font or font library is needed.

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

use super::{Arm, Study};
use crate::error::{CliError, CliResult};
use crate::output::{write_text, write_via};

/// The colour of each method.
fn colour(arm: Arm) -> RGBColor {
    match arm {
        Arm::RandomWalk => RGBColor(120, 120, 120),
        Arm::Kameleon(bias) => match bias {
            graspmc::learner::Bias::Impartial => RGBColor(31, 119, 180),
            graspmc::learner::Bias::Weak => RGBColor(44, 160, 44),
            graspmc::learner::Bias::Strong => RGBColor(214, 39, 40),
        },
    }
}

/// The largest circle radius of the dispersion plot, in pixels.
const MAX_RADIUS: f64 = 18.0;

/// Registers the embedded font as plotters' `sans-serif` (once per process).
fn register_font() {
    static REGISTER: Once = Once::new();
    REGISTER.call_once(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
            .unwrap_or_else(|_| panic!("the embedded DejaVu Sans is a valid font"));
    });
}

/// A figure that can be drawn on any plotters backend.
pub(super) trait Figure {
    /// Its size in pixels.
    fn size(&self) -> (u32, u32);
    /// Draws it on `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

/// A drawing error as text.
pub(super) fn text<E: std::fmt::Display>(error: E) -> String {
    error.to_string()
}

/// Draws `figure` into `<out>/<stem>.png` and `<out>/<stem>.svg`, each written atomically.
pub(super) fn save(figure: &impl Figure, out: &Path, stem: &str) -> CliResult<()> {
    register_font();
    write_via(&out.join(format!("{stem}.png")), |temporary| {
        let root = BitMapBackend::new(temporary, figure.size()).into_drawing_area();
        figure.draw(&root)?;
        root.present().map_err(text)
    })?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, figure.size()).into_drawing_area();
        figure
            .draw(&root)
            .and_then(|()| root.present().map_err(text))
            .map_err(|e| CliError::failure(format!("drawing {stem}.svg: {e}")))?;
    }
    write_text(&out.join(format!("{stem}.svg")), &svg)
}

/// Draws every figure of `study` into `out`.
pub fn draw_all(out: &Path, study: &Study) -> CliResult<()> {
    save(&Dispersion { study }, out, "dispersion")?;
    for (object, studied) in study.objects.iter().enumerate() {
        save(
            &GraspPositions { study, object },
            out,
            &format!("grasps-{}", studied.name),
        )?;
    }
    Ok(())
}

/// Fig. 2: per object, the distinct grasps each run found against c, a circle per run whose
/// area is proportional to the spread of its grasps, coloured by bias; the random walk's mean
/// as a grey line.
struct Dispersion<'a> {
    study: &'a Study,
}

impl Figure for Dispersion<'_> {
    fn size(&self) -> (u32, u32) {
        (560 * self.study.objects.len().max(1) as u32, 480)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let study = self.study;
        root.fill(&WHITE).map_err(text)?;
        let largest_spread = study
            .runs
            .iter()
            .filter(|r| r.arm != Arm::RandomWalk)
            .map(|r| r.stats.grasp_spread)
            .fold(0.0, f64::max);
        let c_max = study.c_values.iter().cloned().fold(0.0, f64::max).max(1e-3) * 1.08;
        let panels = root.split_evenly((1, study.objects.len().max(1)));
        for (object, panel) in panels.iter().enumerate() {
            let runs: Vec<_> = study.runs.iter().filter(|r| r.object == object).collect();
            let most = runs.iter().map(|r| r.stats.distinct_grasps).max().unwrap_or(0);
            let mut chart = ChartBuilder::on(panel)
                .caption(study.objects[object].name.as_str(), ("sans-serif", 22))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(52)
                .build_cartesian_2d(0.0..c_max, 0.0..(most as f64 * 1.15).max(10.0))
                .map_err(text)?;
            chart
                .configure_mesh()
                .x_desc("c")
                .y_desc("distinct valid grasps")
                .light_line_style(WHITE)
                .draw()
                .map_err(text)?;
            let walks: Vec<f64> = runs
                .iter()
                .filter(|r| r.arm == Arm::RandomWalk)
                .map(|r| r.stats.distinct_grasps as f64)
                .collect();
            if !walks.is_empty() {
                let mean = walks.iter().sum::<f64>() / walks.len() as f64;
                let grey = colour(Arm::RandomWalk);
                chart
                    .draw_series(LineSeries::new(
                        [(0.0, mean), (c_max, mean)],
                        grey.stroke_width(2),
                    ))
                    .map_err(text)?
                    .label(format!("random walk (mean of {})", walks.len()))
                    .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], grey.stroke_width(2)));
            }
            for &bias in &study.biases {
                let arm = Arm::Kameleon(bias);
                let hue = colour(arm);
                let circles = runs.iter().filter(|r| r.arm == arm).map(|r| {
                    let radius = if largest_spread > 0.0 {
                        MAX_RADIUS * (r.stats.grasp_spread / largest_spread).sqrt()
                    } else {
                        0.0
                    };
                    Circle::new(
                        (r.c, r.stats.distinct_grasps as f64),
                        radius.max(2.0),
                        hue.mix(0.35).filled(),
                    )
                });
                chart
                    .draw_series(circles)
                    .map_err(text)?
                    .label(bias.name())
                    .legend(move |(x, y)| Circle::new((x + 8, y), 5, hue.mix(0.6).filled()));
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(text)?;
        }
        Ok(())
    }
}

/// One object's learned grasp positions (every run, coloured by method) in the x–y and x–z
/// planes of the object frame, over its mesh's vertices, with the demonstrations as crosses.
struct GraspPositions<'a> {
    study: &'a Study,
    object: usize,
}

/// At most this many mesh vertices are drawn as the object's outline.
const OUTLINE_POINTS: usize = 4000;

impl Figure for GraspPositions<'_> {
    fn size(&self) -> (u32, u32) {
        (1200, 620)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let studied = &self.study.objects[self.object];
        root.fill(&WHITE).map_err(text)?;
        let root = root
            .titled(
                &format!("{}: learned grasp positions (cm, object frame)", studied.name),
                ("sans-serif", 22),
            )
            .map_err(text)?;
        let runs: Vec<_> = self
            .study
            .runs
            .iter()
            .filter(|r| r.object == self.object)
            .collect();
        let vertices = studied.object.mesh().vertices();
        let stride = vertices.len().div_ceil(OUTLINE_POINTS).max(1);
        let centimetres = |p: &nalgebra::Vector3<f64>| [p.x * 100.0, p.y * 100.0, p.z * 100.0];
        let mut everything: Vec<[f64; 3]> = vertices.iter().map(centimetres).collect();
        everything.extend(
            runs.iter()
                .flat_map(|r| r.grasps.iter().map(|g| centimetres(g.pose.position()))),
        );
        everything.extend(
            studied
                .demonstrations
                .iter()
                .map(|d| centimetres(d.pose.position())),
        );
        let panels = root.split_evenly((1, 2));
        for (panel, (second, second_name)) in panels.iter().zip([(1, "y"), (2, "z")]) {
            let (x_range, y_range) = square_ranges(&everything, 0, second);
            let mut chart = ChartBuilder::on(panel)
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(48)
                .build_cartesian_2d(x_range, y_range)
                .map_err(text)?;
            chart
                .configure_mesh()
                .x_desc("x (cm)")
                .y_desc(format!("{second_name} (cm)"))
                .light_line_style(WHITE)
                .draw()
                .map_err(text)?;
            let outline = vertices
                .iter()
                .step_by(stride)
                .map(&centimetres)
                .map(|p| Circle::new((p[0], p[second]), 1, RGBColor(200, 200, 200).filled()));
            chart.draw_series(outline).map_err(text)?;
            let mut arms: Vec<Arm> = Vec::new();
            for run in &runs {
                if !arms.contains(&run.arm) {
                    arms.push(run.arm);
                }
            }
            for arm in arms {
                let hue = colour(arm);
                let points = runs
                    .iter()
                    .filter(|r| r.arm == arm)
                    .flat_map(|r| r.grasps.iter().map(|g| centimetres(g.pose.position())))
                    .map(|p| Circle::new((p[0], p[second]), 2, hue.mix(0.45).filled()));
                chart
                    .draw_series(points)
                    .map_err(text)?
                    .label(arm.name())
                    .legend(move |(x, y)| Circle::new((x + 8, y), 4, hue.filled()));
            }
            let demonstrations = studied
                .demonstrations
                .iter()
                .map(|d| centimetres(d.pose.position()))
                .map(|p| Cross::new((p[0], p[second]), 7, BLACK.stroke_width(3)));
            chart
                .draw_series(demonstrations)
                .map_err(text)?
                .label("demonstrations")
                .legend(|(x, y)| Cross::new((x + 8, y), 5, BLACK.stroke_width(2)));
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(text)?;
        }
        Ok(())
    }
}

/// Ranges of coordinates `first` and `second` of `points` with a margin, widened to the same
/// span so that the projection keeps the object's proportions in a square panel.
fn square_ranges(
    points: &[[f64; 3]],
    first: usize,
    second: usize,
) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let bounds = |axis: usize| {
        points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p[axis]), hi.max(p[axis]))
            })
    };
    let (a, b) = (bounds(first), bounds(second));
    let span = ((a.1 - a.0).max(b.1 - b.0) * 1.1).max(1.0);
    let centred = |(lo, hi): (f64, f64)| {
        let middle = (lo + hi) / 2.0;
        middle - span / 2.0..middle + span / 2.0
    };
    (centred(a), centred(b))
}
