//! The watch over the session's connections: the routers and peers it is connected to, polled
//! every [`POLL`]. A connection that closes is a [`LinkLoss`]: reported on stderr at once, by what
//! it means at that point of the run (before it nothing was published; during it subscribers
//! behind it may miss states; after it, it is most often a subscriber that has read the run and
//! left), kept for the final status when it happens during the run, and announced by a `reconnected` status when a
//! connection comes up again (with the final status once more if the run is over), as soon as a
//! subscriber of the status key is known again (at most [`ANNOUNCE_WAIT`] later). The time of
//! the last change (a connection, or the state key's matching status) tells when the view of the
//! network has settled.

use crate::node::StatusOut;
use crate::payload::{LinkLoss, Status, Whatami};
use crate::say;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};
use zenoh::{Session, Wait};

/// How often the connections are looked at.
pub const POLL: Duration = Duration::from_millis(20);

/// zid → `router` or `peer`.
type Connected = BTreeMap<String, Whatami>;

/// Where the run is, for what a closed connection means.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    Before,
    During,
    After,
}

struct State {
    current: Connected,
    changed: Instant,
    phase: Phase,
    run_losses: Vec<LinkLoss>,
    /// Losses not yet announced by a `reconnected` status.
    unannounced: Vec<LinkLoss>,
    /// `reconnected` statuses waiting for a subscriber of the status key, since when.
    pending: Vec<Status>,
    pending_since: Instant,
}

struct Shared {
    quit: AtomicBool,
    state: Mutex<State>,
}

impl Shared {
    fn state(&self) -> std::sync::MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

/// The watch; its thread ends when it is dropped.
pub struct Links {
    shared: Arc<Shared>,
    thread: Option<JoinHandle<()>>,
}

fn connected(session: &Session) -> Connected {
    let mut c = Connected::new();
    for z in session.info().routers_zid().wait() {
        c.insert(z.to_string(), Whatami::Router);
    }
    for z in session.info().peers_zid().wait() {
        c.insert(z.to_string(), Whatami::Peer);
    }
    c
}

impl Links {
    /// Starts watching `session`; `published` is the number of states published so far, `status`
    /// where the `reconnected` statuses go.
    pub fn start(session: Session, published: Arc<AtomicU64>, status: Arc<StatusOut>) -> Result<Links, String> {
        let shared = Arc::new(Shared {
            quit: AtomicBool::new(false),
            state: Mutex::new(State {
                current: connected(&session),
                changed: Instant::now(),
                phase: Phase::Before,
                run_losses: Vec::new(),
                unannounced: Vec::new(),
                pending: Vec::new(),
                pending_since: Instant::now(),
            }),
        });
        let s = shared.clone();
        let thread = std::thread::Builder::new()
            .name("links".into())
            .spawn(move || {
                while !s.quit.load(Ordering::Relaxed) {
                    std::thread::sleep(POLL);
                    crate::no_unwind("the connection watch", || poll(&s, &session, &published, &status));
                }
            })
            .map_err(|e| format!("cannot start the connection watch: {e}"))?;
        Ok(Links { shared, thread: Some(thread) })
    }

    /// Records a change worth settling after (the state key's matching status changed).
    pub fn touch(&self) {
        self.shared.state().changed = Instant::now();
    }

    /// Time since the last change of the connections or of the matching status.
    pub fn quiet_for(&self) -> Duration {
        self.shared.state().changed.elapsed()
    }

    /// From now on a lost connection counts against the run.
    pub fn begin_run(&self) {
        self.shared.state().phase = Phase::During;
    }

    /// The connections lost during the run.
    pub fn end_run(&self) -> Vec<LinkLoss> {
        let mut s = self.shared.state();
        s.phase = Phase::After;
        s.run_losses.clone()
    }
}

impl Drop for Links {
    fn drop(&mut self) {
        self.shared.quit.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// How long a `reconnected` status waits for a subscriber of the status key to be known again
/// (the subscribers reconnect on their own schedule) before it goes out anyway.
const ANNOUNCE_WAIT: Duration = Duration::from_secs(10);

fn poll(shared: &Shared, session: &Session, published: &AtomicU64, status: &StatusOut) {
    let now = connected(session);
    let published = published.load(Ordering::Relaxed);
    let announce = {
        let mut s = shared.state();
        if now != s.current {
            changes(&mut s, now, published);
        }
        let due = !s.pending.is_empty() && (status.has_subscriber() || s.pending_since.elapsed() >= ANNOUNCE_WAIT);
        if due { std::mem::take(&mut s.pending) } else { Vec::new() }
    };
    for a in announce {
        if let Err(e) = status.publish(a).and_then(|()| status.republish_final()) {
            say!("announcing the reconnection: {e}");
        }
    }
}

/// Records what changed from `s.current` to `now`: losses, and connections after a loss.
fn changes(s: &mut State, now: Connected, published: u64) {
    let lost: Vec<LinkLoss> = s
        .current
        .iter()
        .filter(|(z, _)| !now.contains_key(*z))
        .map(|(zid, &whatami)| LinkLoss { zid: zid.clone(), whatami, published })
        .collect();
    for l in &lost {
        say!("{}", loss_text(s.phase, l));
    }
    if s.phase == Phase::During {
        s.run_losses.extend(lost.iter().cloned());
    }
    s.unannounced.extend(lost);
    let gained: Vec<(&String, &Whatami)> = now.iter().filter(|(z, _)| !s.current.contains_key(*z)).collect();
    for (zid, whatami) in gained {
        if !s.unannounced.is_empty() {
            let lost = std::mem::take(&mut s.unannounced);
            say!(
                "connected to {whatami} {zid} after losing {} connection(s): states published meanwhile are in the history",
                lost.len()
            );
            if s.pending.is_empty() {
                s.pending_since = Instant::now();
            }
            s.pending.push(Status::Reconnected { zid: zid.clone(), whatami: *whatami, published, lost });
        }
    }
    s.current = now;
    s.changed = Instant::now();
}

/// The stderr line of a connection that closed: what it means depends on where the run is.
fn loss_text(phase: Phase, l: &LinkLoss) -> String {
    let LinkLoss { zid, whatami, published } = l;
    match phase {
        Phase::Before => {
            format!("the connection to {whatami} {zid} closed before the run: nothing was published to miss")
        }
        Phase::During => format!(
            "lost the connection to {whatami} {zid} during the run, with {published} states published: subscribers \
             behind it may miss states from about there on; they are in the history (the reader fetches them), and \
             the node will exit with status 3"
        ),
        Phase::After => format!(
            "the connection to {whatami} {zid} closed after the run ({published} states published): that is how a \
             subscriber that has read the run leaves, nothing to do; only one cut off before it had read every \
             state misses some, and it can still query them from the history while the node holds"
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_closed_connection_is_reported_by_what_it_means_at_that_point_of_the_run() {
        let l = LinkLoss { zid: "ab12".into(), whatami: Whatami::Peer, published: 30 };
        let during = loss_text(Phase::During, &l);
        assert!(during.starts_with("lost the connection to peer ab12 during the run, with 30 states published"));
        assert!(during.contains("may miss") && during.contains("status 3"), "{during}");
        for phase in [Phase::Before, Phase::After] {
            let t = loss_text(phase, &l);
            assert!(!t.contains("lost") && !t.contains("may miss") && !t.contains("status 3"), "{t}");
        }
        assert!(loss_text(Phase::After, &l).contains("closed after the run (30 states published)"));
    }
}
