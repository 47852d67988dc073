//! Bounds on what a client may send: message size, message rate, open sessions.
//!
//! A pointer moves at most at the display's rate (60–240 events/s); the defaults leave room
//! for that and refuse floods. A message over the size limit closes the socket (the
//! WebSocket layer refuses to buffer it); one over the rate limit is dropped with an error
//! frame and the session goes on.

use std::time::Instant;

use crate::ServeError;

/// The server's bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Largest WebSocket message accepted from a client, bytes.
    pub max_message_bytes: usize,
    /// Sustained client messages per second per socket.
    pub messages_per_s: f64,
    /// Messages a socket may send in a burst above the sustained rate.
    pub burst: f64,
    /// Sessions (open Play/Watch sockets) at once; one more is refused.
    pub max_sessions: usize,
    /// Re-simulated Browse episodes kept in memory.
    pub replay_cache: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_message_bytes: 16 * 1024,
            messages_per_s: 250.0,
            burst: 500.0,
            max_sessions: 16,
            replay_cache: 32,
        }
    }
}

impl Limits {
    /// Checks that every bound is usable.
    pub fn validate(&self) -> Result<(), ServeError> {
        let ok = self.max_message_bytes >= 256
            && self.messages_per_s.is_finite()
            && self.messages_per_s > 0.0
            && self.burst.is_finite()
            && self.burst >= 1.0
            && self.max_sessions >= 1;
        if ok {
            Ok(())
        } else {
            Err(ServeError::Config(format!("unusable limits {self:?}")))
        }
    }
}

/// A token bucket: `rate` tokens per second, at most `burst` stored, one per message.
#[derive(Debug, Clone)]
pub struct TokenBucket {
    rate: f64,
    burst: f64,
    tokens: f64,
    last: Instant,
}

impl TokenBucket {
    /// A full bucket.
    pub fn new(rate: f64, burst: f64, now: Instant) -> TokenBucket {
        TokenBucket {
            rate,
            burst,
            tokens: burst,
            last: now,
        }
    }

    /// Takes a token if there is one at time `now`.
    pub fn allow(&mut self, now: Instant) -> bool {
        let dt = now.saturating_duration_since(self.last).as_secs_f64();
        self.last = now;
        self.tokens = (self.tokens + dt * self.rate).min(self.burst);
        if self.tokens >= 1.0 {
            self.tokens -= 1.0;
            true
        } else {
            false
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn bucket_allows_the_burst_then_the_rate() {
        let t0 = Instant::now();
        let mut b = TokenBucket::new(10.0, 5.0, t0);
        assert_eq!((0..8).filter(|_| b.allow(t0)).count(), 5);
        // 0.5 s later: 5 more tokens (10/s), never more than the burst.
        let t1 = t0 + Duration::from_millis(500);
        assert_eq!((0..8).filter(|_| b.allow(t1)).count(), 5);
        let t2 = t1 + Duration::from_secs(100);
        assert_eq!((0..8).filter(|_| b.allow(t2)).count(), 5);
        assert!(Limits::default().validate().is_ok());
        let bad = Limits {
            max_sessions: 0,
            ..Limits::default()
        };
        assert!(bad.validate().is_err());
    }
}
