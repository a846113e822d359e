//! `stragen learn --map M --stream -`: a map learning from rows as a robot publishes them.

use crate::common::{ExtraArgs, Files, outside_line};
use anyhow::{Context, Result, bail};
use std::io::BufRead;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};
use stragen_groups::stream::RowStream;
use stragen_map::{Learned, Map};

/// Set while `learn` streams: SIGINT or SIGTERM then asks it to stop (after a complete
/// checkpoint) instead of ending the process at once.
pub(crate) static STREAMING: AtomicBool = AtomicBool::new(false);
/// Set by the signal handler while [`STREAMING`].
pub(crate) static STOP: AtomicBool = AtomicBool::new(false);

/// Options of `stragen learn`.
#[derive(clap::Args, Debug)]
pub(crate) struct LearnArgs {
    /// The map that learns (its layout, normalization and parameters).
    #[arg(long)]
    map: PathBuf,
    /// Where rows come from: `-` for standard input, or a file or named pipe. CSV with a
    /// header row naming the layout's columns, or JSON lines (`{"q1": 0.1, …}` per
    /// line), recognised by the first byte.
    #[arg(long)]
    stream: PathBuf,
    #[command(flatten)]
    extra: ExtraArgs,
    /// Where the map is checkpointed [default: over --map].
    #[arg(long, short = 'o')]
    out: Option<PathBuf>,
    /// Checkpoint after this many rows.
    #[arg(long, default_value_t = 100_000)]
    checkpoint_rows: u64,
    /// Checkpoint after this many seconds with rows learnt since the last checkpoint.
    #[arg(long, default_value_t = 10.0)]
    checkpoint_seconds: f64,
    /// Refuse a row outside the range the map was trained on (stop there, after a
    /// checkpoint of the rows before it) instead of clamping it.
    #[arg(long)]
    strict: bool,
}

impl LearnArgs {
    pub(crate) fn files(&self) -> Files {
        let stream = (self.stream != Path::new("-")).then_some(self.stream.as_path());
        Files::default()
            .input("--stream", stream)
            .in_place("--map", &self.map)
            .output("-o", self.out.as_deref())
    }
}

/// What the reading thread sends: a row, the end of the stream, or its error.
enum Message {
    Row(Box<[f64]>),
    End,
    Failed(anyhow::Error),
}

/// Rows in flight between the reader and the learner, at most: a stream faster than the
/// map learns waits in its pipe, not in memory.
const IN_FLIGHT: usize = 4096;

pub(crate) fn learn(args: LearnArgs, quiet: bool) -> Result<()> {
    if args.checkpoint_rows == 0 {
        bail!("--checkpoint-rows must be at least 1");
    }
    if !(args.checkpoint_seconds.is_finite() && args.checkpoint_seconds > 0.0) {
        bail!("--checkpoint-seconds must be a positive number of seconds");
    }
    let mut map = Map::load(&args.map)?;
    if map.node_count() < 2 {
        bail!(
            "{}: {} node(s); a map learns from two on (train it first)",
            args.map.display(),
            map.node_count()
        );
    }
    let out = args.out.clone().unwrap_or_else(|| args.map.clone());
    let (send, rows) = mpsc::sync_channel(IN_FLIGHT);
    let reader = spawn_reader(&args, &map, send)?;
    STREAMING.store(true, Ordering::SeqCst);
    let result = run(&args, &mut map, &out, &rows, quiet);
    STREAMING.store(false, Ordering::SeqCst);
    // The reader may be blocked on a silent pipe: it is not waited for.
    drop(reader);
    result
}

/// The reading thread: opens the stream (standard input or a file), reads its header and
/// sends each row.
fn spawn_reader(
    args: &LearnArgs,
    map: &Map,
    send: mpsc::SyncSender<Message>,
) -> Result<std::thread::JoinHandle<()>> {
    let path = args.stream.clone();
    let layout = map.layout().clone();
    let extra = args.extra.columns();
    let input: Box<dyn BufRead + Send> = if path == Path::new("-") {
        Box::new(std::io::BufReader::new(std::io::stdin()))
    } else {
        Box::new(std::io::BufReader::new(
            std::fs::File::open(&path)
                .with_context(|| format!("cannot read {}", path.display()))?,
        ))
    };
    let name = if path == Path::new("-") {
        PathBuf::from("standard input")
    } else {
        path.clone()
    };
    Ok(std::thread::spawn(move || {
        let mut stream = match RowStream::new(input, &name, &layout, extra) {
            Ok(stream) => stream,
            Err(e) => {
                let _ = send.send(Message::Failed(e.into()));
                return;
            }
        };
        if !stream.ignored_columns().is_empty() {
            errln!(
                "note: {}: column(s) not in the layout left out: {}",
                name.display(),
                stream.ignored_columns().join(", ")
            );
        }
        let mut row = vec![0.0; layout.dim()];
        loop {
            let message = match stream.next_row(&mut row) {
                Ok(true) => Message::Row(row.clone().into_boxed_slice()),
                Ok(false) => Message::End,
                Err(e) => Message::Failed(e.into()),
            };
            let last = !matches!(message, Message::Row(_));
            if send.send(message).is_err() || last {
                return;
            }
        }
    }))
}

/// Learns every row as it comes, checkpointing; the checkpoint at the end, whatever ends
/// it (the stream's end, an error, a signal).
fn run(
    args: &LearnArgs,
    map: &mut Map,
    out: &Path,
    rows: &mpsc::Receiver<Message>,
    quiet: bool,
) -> Result<()> {
    let started = Instant::now();
    let every = Duration::from_secs_f64(args.checkpoint_seconds);
    let normalization = map.normalization().clone();
    let dim = normalization.dim();
    let mut normalized = vec![0.0; dim];
    let (mut learnt, mut inserted, mut clamped) = (0u64, 0u64, 0u64);
    let mut since = 0u64;
    let mut last_checkpoint = Instant::now();
    let nodes_before = map.node_count();
    let checkpoint = |map: &Map, learnt: u64, why: &str| -> Result<()> {
        map.save(out)?;
        if !quiet {
            let seconds = started.elapsed().as_secs_f64();
            errln!(
                "learn: {learnt} rows ({:.0} rows/s), {} nodes, {} edges; checkpoint {} ({why})",
                learnt as f64 / seconds.max(1e-9),
                map.node_count(),
                map.edge_count(),
                out.display()
            );
        }
        Ok(())
    };
    let ended: Result<&str> = loop {
        if STOP.load(Ordering::SeqCst) {
            break Ok("interrupted");
        }
        let message = match rows.recv_timeout(Duration::from_millis(100)) {
            Ok(message) => message,
            Err(mpsc::RecvTimeoutError::Timeout) => {
                if since > 0 && last_checkpoint.elapsed() >= every {
                    checkpoint(map, learnt, "time")?;
                    since = 0;
                    last_checkpoint = Instant::now();
                }
                continue;
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => break Ok("the end of the stream"),
        };
        let mut row = match message {
            Message::Row(row) => row,
            Message::End => break Ok("the end of the stream"),
            Message::Failed(e) => break Err(e),
        };
        let outside = normalization.out_of_range(&row);
        if !outside.is_empty() {
            if args.strict {
                break Err(anyhow::anyhow!(
                    "{} (row {} of the stream); --strict: stopped there",
                    outside_line(&args.stream, map, &outside),
                    learnt + 1
                ));
            }
            normalization.clamp_rows(&mut row);
            clamped += 1;
        }
        normalization.normalize_row(&row, &mut normalized);
        if let Learned::Inserted { .. } = map.learn(&normalized)? {
            inserted += 1;
        }
        learnt += 1;
        since += 1;
        if since >= args.checkpoint_rows || last_checkpoint.elapsed() >= every {
            checkpoint(
                map,
                learnt,
                if since >= args.checkpoint_rows {
                    "rows"
                } else {
                    "time"
                },
            )?;
            since = 0;
            last_checkpoint = Instant::now();
        }
    };
    // The last checkpoint, complete, whatever ended the stream.
    if since > 0 || learnt == 0 {
        checkpoint(map, learnt, "at the end")?;
    }
    if clamped > 0 {
        errln!(
            "note: {clamped} of {learnt} rows lay outside the range the map was trained on and were clamped to it (--strict refuses them)"
        );
    }
    let why = ended?;
    outln!(
        "learnt {learnt} rows in {:.3} s: {nodes_before} → {} nodes ({inserted} inserted), ended by {why}",
        started.elapsed().as_secs_f64(),
        map.node_count()
    )?;
    crate::common::wrote(
        quiet,
        out,
        format_args!("map, {}", crate::mapcmd::map_summary(map)),
    )?;
    if why == "interrupted" {
        // As every command ends on a signal.
        std::process::exit(130);
    }
    Ok(())
}
