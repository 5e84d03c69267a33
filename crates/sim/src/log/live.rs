//! The live view of a run: the log's channels served over the Foxglove WebSocket protocol
//! (the Foxglove SDK's server), so that the Foxglove app connects and watches while the run
//! goes.
//!
//! The server is a sink of the log's context: the log's own thread, which already encodes
//! every period's messages, gives them to it as well (and to the MCAP file when there is
//! one); the control loop does nothing more for it. Nothing on the way waits for a viewer:
//!
//! - the SDK queues at most [`CLIENT_BACKLOG`] messages per client and, when a client is
//!   slow, drops its oldest ones (the SDK does not count them);
//! - a live run without a file hands its periods to the log's thread without waiting:
//!   when that thread is behind, the period is dropped and counted ([`LiveSummary::dropped`]).
//!   With a file, the control loop waits for the file as before, and nothing is dropped.

use std::net::SocketAddr;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Duration;

use foxglove::websocket::{ChannelView, Client, ServerListener};
use foxglove::{Context, WebSocketServer, WebSocketServerHandle};
use serde::Serialize;

use crate::error::{Result, SimError};

/// The address the live view is served on by default.
pub const DEFAULT_ADDR: &str = "127.0.0.1:8765";

/// Messages the SDK queues for each client at most (its default is 1024): about 80 periods
/// of the log's 13 channels at most, 0.08 s of a paced run at 1 kHz.
pub const CLIENT_BACKLOG: usize = 1024;

/// How long [`LiveServer::stop`] waits for the clients' connections to close.
pub const SHUTDOWN: Duration = Duration::from_secs(2);

/// The counters of the live view, shared with the SDK's listener and the log's thread.
#[derive(Debug, Default)]
pub(crate) struct Counters {
    pub(crate) clients: AtomicU64,
    pub(crate) subscriptions: AtomicU64,
    pub(crate) sent: AtomicU64,
    pub(crate) dropped: AtomicU64,
}

impl ServerListener for Counters {
    fn on_client_connect(&self) {
        self.clients.fetch_add(1, Ordering::Relaxed);
    }

    fn on_subscribe(&self, _client: Client, _channel: ChannelView) {
        self.subscriptions.fetch_add(1, Ordering::Relaxed);
    }
}

/// What the live view did during a run (the `live` object of the run's summary JSON).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct LiveSummary {
    /// The address served, `host:port`.
    pub addr: String,
    /// Clients that connected.
    pub clients: u64,
    /// Channel subscriptions of those clients.
    pub subscriptions: u64,
    /// Periods given to the server (each period is one message per channel, to every
    /// subscribed client).
    pub sent: u64,
    /// Periods dropped before the server because the log's thread was behind (a live run
    /// without a file only). The SDK's own drops at a slow client's queue (oldest first,
    /// beyond [`CLIENT_BACKLOG`] messages) are not counted by the SDK and not included.
    pub dropped: u64,
    /// The SDK's queue per client, in messages ([`CLIENT_BACKLOG`]).
    pub client_backlog: usize,
}

/// A running live server and the context its channels are logged on.
pub struct LiveServer {
    ctx: Arc<Context>,
    handle: Option<WebSocketServerHandle>,
    counters: Arc<Counters>,
    addr: SocketAddr,
}

fn live_error(message: impl std::fmt::Display) -> SimError {
    SimError::Link {
        link: "live",
        message: message.to_string(),
    }
}

impl LiveServer {
    /// Starts serving on `addr` (`host:port`; port 0 picks a free one). An address that does
    /// not parse or cannot be bound (already in use, say) is an error.
    pub fn start(addr: &str) -> Result<Self> {
        let parsed: SocketAddr = addr
            .parse()
            .map_err(|e| live_error(format!("`{addr}` is not an address `host:port`: {e}")))?;
        let ctx = Context::new();
        let counters = Arc::new(Counters::default());
        let handle = WebSocketServer::new()
            .name("orbhls")
            .bind(parsed.ip().to_string(), parsed.port())
            .message_backlog_size(CLIENT_BACKLOG)
            .listener(counters.clone())
            .context(&ctx)
            .start_blocking()
            .map_err(|e| live_error(format!("cannot serve on {addr}: {e}")))?;
        let addr = SocketAddr::new(parsed.ip(), handle.port());
        Ok(Self {
            ctx,
            handle: Some(handle),
            counters,
            addr,
        })
    }

    /// The address served (with the port picked when 0 was asked for).
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// The context the log's channels go on.
    pub(crate) fn context(&self) -> &Arc<Context> {
        &self.ctx
    }

    /// The counters the log's thread adds to.
    pub(crate) fn counters(&self) -> &Arc<Counters> {
        &self.counters
    }

    /// What the live view did so far.
    pub fn summary(&self) -> LiveSummary {
        let c = &self.counters;
        LiveSummary {
            addr: self.addr.to_string(),
            clients: c.clients.load(Ordering::Relaxed),
            subscriptions: c.subscriptions.load(Ordering::Relaxed),
            sent: c.sent.load(Ordering::Relaxed),
            dropped: c.dropped.load(Ordering::Relaxed),
            client_backlog: CLIENT_BACKLOG,
        }
    }

    /// Clients connected now.
    pub fn client_count(&self) -> usize {
        self.handle.as_ref().map_or(0, |h| h.client_count())
    }

    /// Stops the server: disconnects every client, waiting at most [`SHUTDOWN`] for their
    /// connections to close (a client that does not read would hold them forever).
    pub fn stop(mut self) {
        self.shutdown();
    }

    fn shutdown(&mut self) {
        let Some(h) = self.handle.take() else {
            return;
        };
        let shutdown = h.stop();
        let (done, closed) = mpsc::sync_channel(1);
        let waiter = std::thread::Builder::new()
            .name("orbhls-live-stop".into())
            .spawn(move || {
                shutdown.wait_blocking();
                let _ = done.send(());
            });
        // Past the bound (or without a thread), the remaining connections are dropped with
        // the process.
        if waiter.is_ok() {
            let _ = closed.recv_timeout(SHUTDOWN);
        }
    }
}

impl Drop for LiveServer {
    fn drop(&mut self) {
        self.shutdown();
    }
}
