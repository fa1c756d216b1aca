//! `felis export-rrd FILE.mcap [--out FILE.rrd]` (issue 9 "Rerun … so `rerun FILE.rrd` shows the
//! trial"): a recording as a Rerun file with the same entities (points with label colours, cluster
//! boxes, slope, goal, contact points, spline, waypoints, the transform tree, time series of
//! joints, forces, base and policies, phase and mode logs). Needs the non-default `rerun` feature
//! (`record::rrd`); without it the command says how to build it. Bad files: the reader's clear
//! error (empty, not MCAP, cut in the header); a cut file exports up to the cut with a warning.

use std::path::PathBuf;

use anyhow::Result;

/// Arguments of `felis export-rrd`.
#[derive(clap::Args)]
pub struct Args {
    /// The recording (.mcap).
    pub file: PathBuf,
    /// The Rerun file to write (default: FILE with the extension .rrd).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// The message of a build without the `rerun` feature.
pub const NOT_BUILT: &str = "this felis was built without Rerun support (the non-default cargo feature `rerun`, which adds the rerun SDK and its few hundred crates): \
     build it with `cargo build --release -p felis-server --features rerun` and run target/release/felis export-rrd again; \
     or open the .mcap itself in Foxglove Studio";

/// The default output: FILE with the extension `.rrd`.
pub fn default_out(file: &std::path::Path) -> PathBuf {
    file.with_extension("rrd")
}

/// Runs `felis export-rrd`.
#[cfg(feature = "rerun")]
pub fn run(args: Args) -> Result<()> {
    let rec = crate::record::Recording::open(&args.file)?;
    let out = args.out.clone().unwrap_or_else(|| default_out(&args.file));
    anyhow::ensure!(out != args.file, "--out {} is the recording itself", out.display());
    let r = crate::record::rrd::export(&rec, &out)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        println!("wrote {} ({:.1} MB): {} messages, {} Rerun log calls; open it with `rerun {}`", r.out.display(), r.bytes as f64 / 1e6, r.messages, r.logged, r.out.display());
        for (topic, n) in &r.skipped {
            println!("  skipped {n} undecodable messages on {topic}");
        }
        for w in &r.warnings {
            println!("  warning: {w}");
        }
    }
    Ok(())
}

/// Runs `felis export-rrd`: without the `rerun` feature, the error that says how to get it.
#[cfg(not(feature = "rerun"))]
pub fn run(args: Args) -> Result<()> {
    let _ = (args.file, args.out, args.json);
    anyhow::bail!(NOT_BUILT)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_output_sits_beside_the_recording() {
        assert_eq!(default_out(std::path::Path::new("runs/rec/a_seed1_001.mcap")), PathBuf::from("runs/rec/a_seed1_001.rrd"));
    }

    #[cfg(not(feature = "rerun"))]
    #[test]
    fn without_the_feature_the_command_says_how_to_build_it() {
        let e = run(Args { file: "x.mcap".into(), out: None, json: false }).unwrap_err().to_string();
        assert!(e.contains("--features rerun") && e.contains("without Rerun support"), "{e}");
    }
}
