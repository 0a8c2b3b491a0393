//! Stopping work that is no longer wanted: a newer edit (a higher
//! generation on the same channel) or the per-render time limit.
//!
//! Every computation the server runs for a request (a preview, a 3D pass,
//! a spectrum, an export) holds a [`Token`] and checks it between rows; a
//! stopped computation returns [`Stop`] and its partial result is dropped.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Why a computation stopped early.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// A newer request on the same channel arrived.
    Superseded,
    /// The render ran past the time limit.
    TimedOut(Duration),
}

impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Stop::Superseded => f.write_str("superseded by a newer edit"),
            Stop::TimedOut(d) => write!(
                f,
                "cut off after {:.1} s (the per-render time limit); make the description cheaper, \
                 lower the size, or bake it with `proctex bake`",
                d.as_secs_f64()
            ),
        }
    }
}

/// The latest generation seen on one channel of one session.
#[derive(Debug, Default)]
pub struct Channel {
    latest: AtomicU64,
}

impl Channel {
    /// Records generation `gen` and returns a token for it, or
    /// [`Stop::Superseded`] if a newer one was already seen.
    pub fn begin(self: &Arc<Self>, gen: u64, limit: Duration) -> Result<Token, Stop> {
        let prev = self.latest.fetch_max(gen, Ordering::SeqCst);
        if prev > gen {
            return Err(Stop::Superseded);
        }
        Ok(Token {
            gen,
            channel: Some(self.clone()),
            start: Instant::now(),
            limit,
        })
    }
}

/// Permission to keep computing: valid while no newer generation arrived
/// on its channel and the time limit has not passed.
#[derive(Clone, Debug)]
pub struct Token {
    gen: u64,
    channel: Option<Arc<Channel>>,
    start: Instant,
    limit: Duration,
}

impl Token {
    /// A token that only the time limit stops (requests without a session).
    #[must_use]
    pub fn timed(limit: Duration) -> Token {
        Token {
            gen: 0,
            channel: None,
            start: Instant::now(),
            limit,
        }
    }

    /// Why to stop now, if at all.
    #[must_use]
    pub fn stop(&self) -> Option<Stop> {
        if let Some(c) = &self.channel {
            if c.latest.load(Ordering::Relaxed) > self.gen {
                return Some(Stop::Superseded);
            }
        }
        (self.start.elapsed() > self.limit).then_some(Stop::TimedOut(self.limit))
    }

    /// `Err` when the computation should stop.
    ///
    /// # Errors
    /// The reason to stop.
    pub fn check(&self) -> Result<(), Stop> {
        self.stop().map_or(Ok(()), Err)
    }

    /// Time since the token was issued.
    #[must_use]
    pub fn elapsed(&self) -> Duration {
        self.start.elapsed()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_newer_generation_stops_older_tokens() {
        let c = Arc::new(Channel::default());
        let t1 = c.begin(1, Duration::from_secs(60)).unwrap();
        assert_eq!(t1.stop(), None);
        let t2 = c.begin(2, Duration::from_secs(60)).unwrap();
        assert_eq!(t1.stop(), Some(Stop::Superseded));
        assert_eq!(t2.stop(), None);
        // An old generation arriving late is refused at once.
        assert_eq!(
            c.begin(1, Duration::from_secs(60)).unwrap_err(),
            Stop::Superseded
        );
        // The same generation again (coarse then full preview) is allowed.
        assert!(c.begin(2, Duration::from_secs(60)).is_ok());
    }

    #[test]
    fn the_time_limit_stops_a_token() {
        let t = Token::timed(Duration::ZERO);
        std::thread::sleep(Duration::from_millis(2));
        assert!(matches!(t.stop(), Some(Stop::TimedOut(_))));
        assert_eq!(Token::timed(Duration::from_secs(3600)).stop(), None);
    }
}
