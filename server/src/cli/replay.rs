//! `felis replay FILE.mcap` (issue 9): reads a recording back with the `mcap` crate and prints its
//! channels, message counts, rates, time range and every warning (a file cut short, foreign, a
//! missing channel, an unknown schema version), or the messages of one topic as JSON lines; with
//! `--bind ADDR:PORT` it serves the operator console from the recording (`serve::replay`: play,
//! pause, seek, speed; robot commands refused).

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
    /// Serve the console from the recording at this address (e.g. 127.0.0.1:8480).
    #[arg(long)]
    pub bind: Option<std::net::SocketAddr>,
    /// With --bind: start paused (the console's Play starts it).
    #[arg(long)]
    pub paused: bool,
    /// With --bind: playback speed, × real time (0.05–20).
    #[arg(long, default_value_t = 1.0)]
    pub speed: f64,
    /// With --bind: start over at the end.
    #[arg(long = "loop")]
    pub repeat: bool,
    /// With --bind: folder of the console bundle (default: the repository's web/).
    #[arg(long)]
    pub web_dir: Option<PathBuf>,
}

/// Runs `felis replay`.
pub fn run(args: Args) -> Result<()> {
    if let Some(bind) = args.bind {
        return serve(&args, bind);
    }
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
                (_, Err(e)) => serde_json::json!({"decode_error": e.to_string()}),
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
            println!("(to watch it in the console: felis replay {} --bind 127.0.0.1:8480)", args.file.display());
        }
    }
    Ok(())
}

fn serve(args: &Args, bind: std::net::SocketAddr) -> Result<()> {
    use crate::serve::replay::{ReplayOptions, ReplaySource};
    let (lo, hi) = felis_shared::protocol::REPLAY_SPEED_RANGE;
    if !(args.speed.is_finite() && (lo as f64..=hi as f64).contains(&args.speed)) {
        bail!("--speed {} is outside {lo}–{hi}× real time", args.speed);
    }
    let src = ReplaySource::load(&args.file)?;
    for w in &src.warnings {
        eprintln!("warning: {w}");
    }
    let banner = format!("REPLAY of {} ({} messages)", args.file.display(), src.messages.len());
    let opts = ReplayOptions { play: !args.paused, speed: args.speed, repeat: args.repeat };
    let link = crate::serve::link::LinkConfig { loopback: bind.ip().is_loopback(), ..crate::serve::link::LinkConfig::new() };
    let server = crate::serve::Server::replay_with(src, opts, args.web_dir.clone(), 16, link)?;
    crate::serve::serve_until_ctrl_c(server, bind, &banner)
}
