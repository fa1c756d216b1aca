//! `felis ctl`: a command-line operator console over the console protocol (issue 33). It speaks
//! what the browser console speaks: `ClientMsg::Auth` with the token, the operator lease
//! (`TakeControl`, granted at once when free, else after the holder's consent or its wait), the
//! heartbeats of the deadman, commands and their replies. `state` reads `/api/state` with the
//! token as a bearer header.
//!
//! A one-shot command (`request`, `mission`, `confirm`) holds the lease only while it runs: once it
//! exits, the deadman stops a robot it left walking or a mission it started within 0.5 s. `hold`
//! keeps the lease (heartbeats) until killed or `--seconds` pass, and applies the commands it
//! reads on its standard input, one a line (`stand`, `start`, `mission start`, `confirm push`, …).

use std::path::PathBuf;
use std::time::Duration;

use anyhow::{Context, Result, bail};
use felis_shared::modes::Request;
use felis_shared::protocol::{self, ClientMsg, Command, Outcome, ServerMsg};
use futures_util::{SinkExt, StreamExt};
use tokio::io::{AsyncBufReadExt, AsyncReadExt, AsyncWriteExt};
use tokio_tungstenite::tungstenite::Message;

/// Arguments of `felis ctl`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The server, `http://HOST:PORT` (a `#token=…` fragment, as `felis serve` prints it, is the token).
    #[arg(long, default_value = "http://127.0.0.1:8480")]
    pub url: String,
    /// The server's token.
    #[arg(long, conflicts_with = "token_file")]
    pub token: Option<String>,
    /// A file holding the server's token (`felis serve --token-file`).
    #[arg(long, value_name = "FILE")]
    pub token_file: Option<PathBuf>,
    /// Longest wait for a reply, s (a takeover waits for the holder besides).
    #[arg(long, default_value_t = 10.0)]
    pub timeout_s: f64,
    /// What to do.
    #[command(subcommand)]
    pub action: Action,
}

/// `felis ctl` actions.
#[derive(Debug, Clone, clap::Subcommand)]
pub enum Action {
    /// Print /api/state (JSON).
    State,
    /// Send one FSM request: stand, sit, emergency-sit, start, pedipulate, push, soft-abort, kill.
    Request {
        /// The request.
        name: String,
    },
    /// Take the lease and keep it alive (heartbeats) until killed or --seconds pass; commands
    /// read from standard input, one a line, are applied meanwhile.
    Hold {
        /// Give the lease up after this long, s.
        #[arg(long)]
        seconds: Option<f64>,
    },
    /// Start or abort the live mission.
    Mission {
        /// start or abort.
        #[arg(value_parser = ["start", "abort"])]
        what: String,
    },
    /// The confirmation the mission waits for: start, pedipulate or push.
    Confirm {
        /// The confirmation.
        name: String,
    },
}

/// The request called `name` (`emergency-sit`, `soft_abort`, `Stand`, …).
pub fn parse_request(name: &str) -> Result<Request> {
    let n: String = name.chars().filter(|c| c.is_ascii_alphanumeric()).collect::<String>().to_ascii_lowercase();
    Ok(match n.as_str() {
        "stand" => Request::Stand,
        "sit" => Request::Sit,
        "emergencysit" => Request::EmergencySit,
        "start" => Request::Start,
        "pedipulate" => Request::Pedipulate,
        "push" => Request::Push,
        "softabort" | "abort" => Request::SoftAbort,
        "kill" => Request::Kill,
        _ => bail!("unknown request {name:?}: stand, sit, emergency-sit, start, pedipulate, push, soft-abort, kill"),
    })
}

/// A line of `hold`'s input as a command (`stand`, `mission start`, `confirm push`, `release`).
pub fn parse_line(line: &str) -> Result<Command> {
    let words: Vec<&str> = line.split_whitespace().collect();
    Ok(match words.as_slice() {
        ["mission", "start"] => Command::MissionStart,
        ["mission", "abort"] => Command::MissionAbort,
        ["confirm", name] => Command::Request(confirmation(name)?),
        ["reset"] => Command::ResetScenario { seed: None },
        ["reset", seed] => Command::ResetScenario { seed: Some(seed.parse().context("reset SEED")?) },
        ["release"] => Command::ReleaseControl,
        ["allow"] => Command::AnswerTakeover { allow: true },
        ["refuse"] => Command::AnswerTakeover { allow: false },
        [name] => Command::Request(parse_request(name)?),
        _ => bail!("expected a request, `mission start|abort`, `confirm NAME`, `reset [SEED]`, `release`, `allow` or `refuse`"),
    })
}

fn confirmation(name: &str) -> Result<Request> {
    let r = parse_request(name)?;
    if !matches!(r, Request::Start | Request::Pedipulate | Request::Push) {
        bail!("a mission confirmation is start, pedipulate or push, not {name}");
    }
    Ok(r)
}

/// `host:port` of an `http://HOST:PORT[/…][#…]` URL.
pub fn host_of(url: &str) -> Result<String> {
    let rest = url.split('#').next().unwrap_or("");
    let rest = rest.strip_prefix("http://").or_else(|| rest.strip_prefix("ws://")).with_context(|| format!("--url {url}: expected http://HOST:PORT"))?;
    let host = rest.split('/').next().unwrap_or("");
    if host.is_empty() {
        bail!("--url {url}: no host");
    }
    Ok(host.to_string())
}

fn token_of(args: &Args) -> Result<Option<String>> {
    if let Some(t) = &args.token {
        return Ok(Some(t.clone()));
    }
    if let Some(f) = &args.token_file {
        return Ok(Some(std::fs::read_to_string(f).with_context(|| format!("token file {}", f.display()))?.trim().to_string()));
    }
    Ok(protocol::token_from_url(&args.url))
}

/// `felis ctl`.
pub fn run(args: Args) -> Result<()> {
    let rt = tokio::runtime::Builder::new_current_thread().enable_all().build().context("starting the async runtime")?;
    rt.block_on(run_async(args))
}

async fn run_async(args: Args) -> Result<()> {
    let host = host_of(&args.url)?;
    let token = token_of(&args)?;
    let timeout = Duration::from_secs_f64(args.timeout_s.max(0.1));
    if let Action::State = args.action {
        let body = http_get(&host, "/api/state", token.as_deref(), timeout).await?;
        println!("{body}");
        return Ok(());
    }
    let token = token.context("robot commands need the token: --token, --token-file, or the URL felis serve printed (#token=…)")?;
    let mut link = Link::connect(&host, &token, timeout).await?;
    match args.action {
        Action::State => unreachable!("answered above"),
        Action::Request { name } => {
            let r = parse_request(&name)?;
            // Kill needs no lease.
            if r != Request::Kill {
                link.take_control().await?;
            }
            link.run(Command::Request(r)).await?;
        }
        Action::Mission { what } => {
            link.take_control().await?;
            link.run(if what == "start" { Command::MissionStart } else { Command::MissionAbort }).await?;
        }
        Action::Confirm { name } => {
            link.take_control().await?;
            link.run(Command::Request(confirmation(&name)?)).await?;
        }
        Action::Hold { seconds } => link.hold(seconds).await?,
    }
    Ok(())
}

/// GET `path` on `host` with the bearer token: the body of a 200, else the status as an error.
async fn http_get(host: &str, path: &str, token: Option<&str>, timeout: Duration) -> Result<String> {
    let fut = async {
        let mut s = tokio::net::TcpStream::connect(host).await.with_context(|| format!("connecting to {host}"))?;
        let auth = token.map(|t| format!("Authorization: Bearer {t}\r\n")).unwrap_or_default();
        s.write_all(format!("GET {path} HTTP/1.1\r\nHost: {host}\r\n{auth}Connection: close\r\n\r\n").as_bytes()).await?;
        let mut buf = Vec::new();
        s.read_to_end(&mut buf).await?;
        anyhow::Ok(String::from_utf8_lossy(&buf).into_owned())
    };
    let text = tokio::time::timeout(timeout, fut).await.context("the server did not answer in time")??;
    let status: u16 = text.split_whitespace().nth(1).and_then(|s| s.parse().ok()).unwrap_or(0);
    let body = text.split_once("\r\n\r\n").map(|(_, b)| b.to_string()).unwrap_or_default();
    if status != 200 {
        bail!("{path}: HTTP {status}: {body}");
    }
    Ok(body)
}

type Ws = tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>>;

/// An authenticated connection.
struct Link {
    ws: Ws,
    next_id: u32,
    timeout: Duration,
    client: u64,
}

impl Link {
    async fn connect(host: &str, token: &str, timeout: Duration) -> Result<Self> {
        let url = format!("ws://{host}/ws");
        let (ws, _) = tokio::time::timeout(timeout, tokio_tungstenite::connect_async(&url)).await.context("connecting in time")?.with_context(|| format!("connecting to {url}"))?;
        let mut link = Self { ws, next_id: 1, timeout, client: 0 };
        link.send(&ClientMsg::Auth { token: token.into(), name: "felis ctl".into() }).await?;
        let session = link
            .wait(|m| match m {
                ServerMsg::Session(s) => Some(Ok(s.clone())),
                ServerMsg::Error { message } => Some(Err(message.clone())),
                _ => None,
            })
            .await?;
        match session {
            Ok(s) if s.authenticated => {
                link.client = s.client;
                Ok(link)
            }
            Ok(s) => bail!("not authenticated: {}", s.message),
            Err(why) => bail!("refused: {why}"),
        }
    }

    async fn send(&mut self, msg: &ClientMsg) -> Result<()> {
        let frame = protocol::encode_client(msg)?;
        self.ws.send(Message::Binary(frame.into())).await.context("sending")
    }

    /// The first message `pick` takes, within the timeout (lease changes are printed meanwhile).
    async fn wait<T>(&mut self, mut pick: impl FnMut(&ServerMsg) -> Option<T>) -> Result<T> {
        self.wait_for(self.timeout, &mut pick).await
    }

    async fn wait_for<T>(&mut self, limit: Duration, pick: &mut impl FnMut(&ServerMsg) -> Option<T>) -> Result<T> {
        let fut = async {
            loop {
                match self.ws.next().await {
                    Some(Ok(Message::Binary(b))) => {
                        let Ok(msg) = protocol::decode_server(&b) else { continue };
                        if let Some(t) = pick(&msg) {
                            return Ok(t);
                        }
                    }
                    Some(Ok(Message::Close(_))) | None => bail!("the server closed the connection"),
                    Some(Err(e)) => bail!("connection: {e}"),
                    Some(Ok(_)) => {}
                }
            }
        };
        tokio::time::timeout(limit, fut).await.context("no answer in time")?
    }

    /// Sends `cmd` and waits for its reply (heartbeats go on meanwhile).
    async fn command(&mut self, cmd: Command, extra_wait: Duration) -> Result<Outcome> {
        let id = self.next_id;
        self.next_id += 1;
        self.send(&ClientMsg::Command { id, cmd }).await?;
        let limit = self.timeout + extra_wait;
        let deadline = tokio::time::Instant::now() + limit;
        loop {
            self.send(&ClientMsg::Heartbeat).await?;
            let step = Duration::from_secs_f64(protocol::HEARTBEAT_PERIOD_S).min(deadline.saturating_duration_since(tokio::time::Instant::now()));
            if step.is_zero() {
                bail!("no reply to {cmd:?} within {limit:?}");
            }
            match self.wait_for(step, &mut |m| if let ServerMsg::Reply(r) = m { (r.id == id).then(|| r.outcome.clone()) } else { None }).await {
                Ok(o) => return Ok(o),
                Err(e) if e.to_string().contains("in time") => continue,
                Err(e) => return Err(e),
            }
        }
    }

    async fn take_control(&mut self) -> Result<()> {
        match self.command(Command::TakeControl, Duration::from_secs_f64(protocol::TAKEOVER_WAIT_S + 1.0)).await? {
            Outcome::Accepted(_) => Ok(()),
            Outcome::Refused(why) => bail!("control not granted: {why}"),
        }
    }

    /// Sends `cmd`, prints its outcome, fails on a refusal.
    async fn run(&mut self, cmd: Command) -> Result<()> {
        match self.command(cmd, Duration::ZERO).await? {
            Outcome::Accepted(mode) => {
                println!("accepted: {}", mode.label());
                if matches!(cmd, Command::MissionStart | Command::Request(Request::Start | Request::Pedipulate)) {
                    eprintln!("note: the lease ends as felis ctl exits; the deadman stops an active robot 0.5 s later (felis ctl hold keeps it)");
                }
                Ok(())
            }
            Outcome::Refused(why) => bail!("refused: {why}"),
        }
    }

    /// Holds the lease: heartbeats, lease changes printed, commands from standard input applied.
    async fn hold(&mut self, seconds: Option<f64>) -> Result<()> {
        self.take_control().await?;
        eprintln!("felis ctl: holding control as console {} (commands on stdin; Ctrl-C ends)", self.client);
        let end = seconds.map(|s| tokio::time::Instant::now() + Duration::from_secs_f64(s.max(0.0)));
        let mut beat = tokio::time::interval(Duration::from_secs_f64(protocol::HEARTBEAT_PERIOD_S));
        let mut lines = tokio::io::BufReader::new(tokio::io::stdin()).lines();
        let mut stdin_open = true;
        loop {
            let until_end = async {
                match end {
                    Some(e) => tokio::time::sleep_until(e).await,
                    None => std::future::pending().await,
                }
            };
            tokio::select! {
                _ = until_end => break,
                _ = tokio::signal::ctrl_c() => break,
                _ = beat.tick() => self.send(&ClientMsg::Heartbeat).await?,
                line = lines.next_line(), if stdin_open => match line {
                    Ok(Some(l)) if l.trim().is_empty() => {}
                    Ok(Some(l)) => match parse_line(&l) {
                        Ok(cmd) => match self.command(cmd, Duration::ZERO).await {
                            Ok(Outcome::Accepted(mode)) => println!("{}: accepted ({})", l.trim(), mode.label()),
                            Ok(Outcome::Refused(why)) => println!("{}: refused: {why}", l.trim()),
                            Err(e) => println!("{}: {e:#}", l.trim()),
                        },
                        Err(e) => println!("{e:#}"),
                    },
                    Ok(None) | Err(_) => stdin_open = false,
                },
                msg = self.ws.next() => match msg {
                    Some(Ok(Message::Binary(b))) => {
                        if let Ok(ServerMsg::Lease(l)) = protocol::decode_server(&b) {
                            if let Some(t) = &l.takeover {
                                eprintln!("felis ctl: {} asks for control; type `refuse` within {} s to keep it", t.label(), protocol::TAKEOVER_WAIT_S);
                            }
                            if l.holder.as_ref().is_none_or(|h| h.client != self.client) {
                                bail!("control lost: now held by {}", l.holder.map_or("nobody".into(), |h| h.label()));
                            }
                        }
                    }
                    Some(Ok(Message::Close(_))) | None => bail!("the server closed the connection"),
                    Some(Err(e)) => bail!("connection: {e}"),
                    Some(Ok(_)) => {}
                },
            }
        }
        self.command(Command::ReleaseControl, Duration::ZERO).await.ok();
        eprintln!("felis ctl: control released");
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_lines_parse() {
        assert_eq!(parse_request("emergency-sit").unwrap(), Request::EmergencySit);
        assert_eq!(parse_request("Soft_Abort").unwrap(), Request::SoftAbort);
        assert!(parse_request("jump").is_err());
        assert_eq!(parse_line("mission start").unwrap(), Command::MissionStart);
        assert_eq!(parse_line("confirm push").unwrap(), Command::Request(Request::Push));
        assert!(parse_line("confirm kill").is_err());
        assert_eq!(parse_line("reset 7").unwrap(), Command::ResetScenario { seed: Some(7) });
        assert_eq!(host_of("http://127.0.0.1:8480/#token=abc").unwrap(), "127.0.0.1:8480");
        assert!(host_of("127.0.0.1:8480").is_err());
    }
}
