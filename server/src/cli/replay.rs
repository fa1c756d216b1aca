//! `felis replay FILE.mcap` (issue 9): reads a recording back with the `mcap` crate and prints its
//! channels, message counts, rates, time range and every warning (a file cut short, foreign, a
//! missing channel, an unknown schema version), or the messages of one topic as JSON lines.
//! Serving a replay to the console (play, pause, seek, speed, robot commands disabled) needs
//! `felis serve` (issue 7), which this build does not have yet: `record::reader::Player` is the
//! clock it will drive.

use std::path::PathBuf;

use anyhow::{Result, bail};

use crate::record::reader::{self, Recording};
use crate::record::Topic;

/// Arguments of `felis replay`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The recording (.mcap).
    pub file: PathBuf,
    /// Print channels, counts, rates, time range and warnings.
    #[arg(long)]
    pub summary: bool,
    /// Print the messages of this topic as JSON lines (time in s, then the message).
    #[arg(long)]
    pub topic: Option<String>,
    /// With --topic: at most this many messages.
    #[arg(long, default_value_t = 20)]
    pub limit: usize,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Runs `felis replay`.
pub fn run(args: Args) -> Result<()> {
    let rec = Recording::open(&args.file)?;
    if let Some(topic) = &args.topic {
        let scan = rec.scan(true);
        for w in &scan.summary.warnings {
            eprintln!("warning: {w}");
        }
        if scan.summary.channel(topic).is_none() {
            let names: Vec<&str> = scan.summary.channels.iter().map(|c| c.topic.as_str()).collect();
            bail!("{}: no channel {topic} (channels: {})", args.file.display(), names.join(", "));
        }
        let Some(t) = Topic::from_name(topic) else { bail!("{topic} is not one of Felis' topics: its messages cannot be decoded") };
        for m in scan.messages.iter().filter(|m| m.topic_name == *topic).take(args.limit) {
            let body = match (m.topic, reader::decode(t, &m.data)) {
                (Some(_), Ok(d)) => d.to_json(),
                (None, _) => serde_json::json!({"undecoded_bytes": m.data.len()}),
                (_, Err(e)) => serde_json::json!({"decode_error": e}),
            };
            println!("{}", serde_json::json!({"t": reader::secs(m.log_time_ns), "seq": m.sequence, "msg": body}));
        }
        return Ok(());
    }
    let summary = rec.summary();
    if args.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        print!("{}", reader::format_summary(&summary));
        if !args.summary {
            println!("(console replay needs `felis serve` (issue 7), not in this build: printed the summary instead)");
        }
    }
    Ok(())
}
