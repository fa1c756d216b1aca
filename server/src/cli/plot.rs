//! `felis plot --csv LOG --out PNG --columns a,b,c`: plots columns of a training log against env steps,
//! one panel each, for the policy cards (their learning curves).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use plotters::prelude::*;

/// Options.
#[derive(clap::Args)]
pub struct Args {
    /// The CSV log (a header row, then numbers).
    #[arg(long)]
    pub csv: PathBuf,
    /// The PNG to write.
    #[arg(long)]
    pub out: PathBuf,
    /// Columns to plot, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "mean_return,mean_episode_length,reward/track_lin_vel_xy_exp,action_std")]
    pub columns: Vec<String>,
    /// Column for the x axis.
    #[arg(long, default_value = "env_steps")]
    pub x: String,
    /// Title.
    #[arg(long, default_value = "training")]
    pub title: String,
}

const FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

fn read(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>)> {
    let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().context("empty CSV")?.split(',').map(String::from).collect();
    let rows = lines.map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap_or(f64::NAN)).collect()).collect();
    Ok((header, rows))
}

/// An x-axis tick label that tells neighbouring ticks apart: whole numbers below a million when the
/// axis spans 10 or more (iterations), else scientific with as many digits as the span needs (env
/// steps), else three decimals.
fn tick_label(v: f64, span: f64) -> String {
    if v.abs() >= 1e6 {
        let digits = (v.abs().log10().floor() - (span / 10.0).log10().floor()).clamp(1.0, 6.0) as usize;
        format!("{v:.digits$e}")
    } else if span >= 10.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.3}")
    }
}

/// Draws the plot.
pub fn run(args: Args) -> Result<()> {
    plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).map_err(|_| anyhow::anyhow!("font"))?;
    let (header, rows) = read(&args.csv)?;
    let col = |name: &str| header.iter().position(|h| h == name).with_context(|| format!("no column {name} in {}", args.csv.display()));
    let xi = col(&args.x)?;
    let cols: Vec<usize> = args.columns.iter().map(|c| col(c)).collect::<Result<_>>()?;
    if rows.is_empty() {
        bail!("{} has no rows", args.csv.display());
    }
    let height = 260 * cols.len() as u32 + 40;
    let root = BitMapBackend::new(&args.out, (900, height)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(&args.title, ("sans-serif", 22))?;
    let panels = root.split_evenly((cols.len(), 1));
    for (panel, &c) in panels.iter().zip(&cols) {
        let pts: Vec<(f64, f64)> = rows.iter().filter_map(|r| Some((*r.get(xi)?, *r.get(c)?))).filter(|(x, y)| x.is_finite() && y.is_finite()).collect();
        if pts.is_empty() {
            continue;
        }
        let (x0, x1) = (pts.first().map(|p| p.0).unwrap_or(0.0), pts.iter().map(|p| p.0).fold(f64::MIN, f64::max));
        let (mut y0, mut y1) = pts.iter().fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
        if y1 - y0 < 1e-12 {
            y0 -= 1.0;
            y1 += 1.0;
        }
        let pad = 0.05 * (y1 - y0);
        let mut chart = ChartBuilder::on(panel)
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(70)
            .caption(&header[c], ("sans-serif", 16))
            .build_cartesian_2d(x0..x1.max(x0 + 1.0), (y0 - pad)..(y1 + pad))?;
        let span = x1.max(x0 + 1.0) - x0;
        chart.configure_mesh().x_desc(&args.x).x_label_formatter(&|v| tick_label(*v, span)).draw()?;
        chart.draw_series(LineSeries::new(pts, &BLUE))?;
    }
    root.present()?;
    println!("wrote {}", args.out.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::tick_label;

    #[test]
    fn tick_labels_tell_neighbouring_ticks_apart() {
        // Iterations 1,576-2,017: 1600 and 1650, not "1.6e3" twice.
        assert_eq!(tick_label(1600.0, 441.0), "1600");
        assert_eq!(tick_label(1650.0, 441.0), "1650");
        // Env steps 0-25 M: 2.0e7, 2.2e7 (ticks ~2 M apart).
        assert_eq!(tick_label(2.0e7, 2.5e7), "2.0e7");
        assert_eq!(tick_label(2.2e7, 2.5e7), "2.2e7");
        // 19-25 M, ticks ~0.5 M apart: 2.05e7.
        assert_eq!(tick_label(2.05e7, 6.0e6), "2.05e7");
        // A 1.8 M span (ticks ~0.2 M apart) needs two digits.
        assert_eq!(tick_label(1.24e7, 2.0e6 * 0.9), "1.24e7");
        assert_eq!(tick_label(0.25, 1.0), "0.250");
    }
}
