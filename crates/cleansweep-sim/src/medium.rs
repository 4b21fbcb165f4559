//! The medium that explicit messages travel on: a queue of messages in flight, delivery with range and
//! loss at the start of a later time unit, each agent's inbox, and the counts for the summary.
//!
//! A message sent in time unit `t` is delivered at the start of `t + delay`, before anyone senses, using
//! the sender's position when it sent and each receiver's position at delivery. Each receiver misses it
//! independently with probability `loss`, drawn from the medium's own RNG stream.

use crate::config::CommSpec;
use cleansweep_behavior::percept::Heard;
use cleansweep_world::team::Teammates;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::VecDeque;

/// The RNG stream of the message medium (losses).
pub const MEDIUM_STREAM: u64 = 1 << 33;

/// The medium's counts, for the summary.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct MessageStats {
    pub sent: u64,
    pub delivered: u64,
    pub lost: u64,
    pub out_of_range: u64,
}

/// A message in flight.
#[derive(Clone, Copy, Debug)]
struct InFlight {
    deliver_at: u64,
    heard: Heard,
}

/// The medium of one run.
#[derive(Clone, Debug)]
pub struct Medium {
    spec: CommSpec,
    in_flight: VecDeque<InFlight>,
    /// Per agent, the latest message heard from each teammate.
    inbox: Vec<Vec<Heard>>,
    rng: ChaCha8Rng,
    stats: MessageStats,
}

impl Medium {
    /// The medium of a team, with an inbox for each of its first `agents` (a team that does not talk
    /// needs none).
    pub fn new(spec: &CommSpec, seed: u64, agents: usize) -> Medium {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(MEDIUM_STREAM);
        Medium {
            spec: spec.clone(),
            in_flight: VecDeque::new(),
            inbox: vec![Vec::new(); agents],
            rng,
            stats: MessageStats::default(),
        }
    }

    /// What agent `a` has heard so far (the latest message from each teammate).
    #[inline]
    pub fn inbox(&self, a: usize) -> &[Heard] {
        // (a team that does not talk has no inboxes)
        self.inbox.get(a).map_or(&[], |heard| heard)
    }

    /// Put a message on the medium in time unit `t`; it is heard from `t + delay`.
    pub fn send(&mut self, t: u64, heard: Heard) {
        self.stats.sent += 1;
        self.in_flight.push_back(InFlight {
            deliver_at: t + self.spec.delay,
            heard,
        });
    }

    /// Deliver every message due at `t`, in the order they were sent, to the teammates in range.
    /// With a finite range, the receivers come from the team's lookup (a large team's buckets), in index
    /// order as a scan gives them, so the losses draw the same numbers.
    pub fn deliver(&mut self, t: u64, team: Teammates<'_>) {
        while self.in_flight.front().is_some_and(|m| m.deliver_at <= t) {
            let m = self.in_flight.pop_front().expect("checked");
            let mut heard = m.heard;
            heard.heard_at = t;
            let Medium {
                spec,
                inbox,
                rng,
                stats,
                ..
            } = self;
            let mut reached = 0u64;
            let reach = if spec.range.is_finite() {
                spec.range
            } else {
                f64::MAX
            };
            team.near(heard.sender as usize, heard.position, reach, |r, q| {
                if (q - heard.position).norm() > spec.range {
                    return;
                }
                reached += 1;
                if spec.loss > 0.0 && rng.random::<f64>() < spec.loss {
                    stats.lost += 1;
                    return;
                }
                stats.delivered += 1;
                let slot = &mut inbox[r];
                match slot.iter_mut().find(|h| h.sender == heard.sender) {
                    Some(h) => *h = heard,
                    None => slot.push(heard),
                }
            });
            let receivers = inbox.len() as u64 - u64::from((heard.sender as usize) < inbox.len());
            stats.out_of_range += receivers - reached;
        }
    }

    pub fn stats(&self) -> MessageStats {
        self.stats
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cleansweep_world::Vec2;

    fn msg(sender: u32, x: f64) -> Heard {
        Heard {
            sender,
            position: Vec2::new(x, 0.0),
            state: 0,
            vacuuming: false,
            claim: None,
            heard_at: 0,
        }
    }

    #[test]
    fn delivers_after_the_delay_within_range_to_everyone_but_the_sender() {
        let spec = CommSpec {
            range: 5.0,
            delay: 2,
            loss: 0.0,
        };
        let mut m = Medium::new(&spec, 1, 3);
        let pos = [
            Vec2::new(0.0, 0.0),
            Vec2::new(3.0, 0.0),
            Vec2::new(9.0, 0.0),
        ];
        m.send(1, msg(0, 0.0));
        m.deliver(2, Teammates::all(&pos));
        assert!(m.inbox(1).is_empty(), "not before t + delay");
        m.deliver(3, Teammates::all(&pos));
        assert_eq!(m.inbox(1).len(), 1);
        assert_eq!(m.inbox(1)[0].heard_at, 3);
        assert!(m.inbox(0).is_empty() && m.inbox(2).is_empty());
        let s = m.stats();
        assert_eq!((s.sent, s.delivered, s.out_of_range, s.lost), (1, 1, 1, 0));
        // a newer message from the same sender replaces the older one
        m.send(3, msg(0, 1.0));
        m.deliver(5, Teammates::all(&pos));
        assert_eq!(m.inbox(1).len(), 1);
        assert_eq!(m.inbox(1)[0].position.x, 1.0);
    }

    #[test]
    fn loss_is_seeded_and_near_its_rate() {
        let spec = CommSpec {
            range: f64::INFINITY,
            delay: 1,
            loss: 0.25,
        };
        let pos = [Vec2::ZERO, Vec2::ZERO];
        let count = |seed| {
            let mut m = Medium::new(&spec, seed, 2);
            for t in 0..4000 {
                m.send(t, msg(0, 0.0));
                m.deliver(t + 1, Teammates::all(&pos));
            }
            m.stats().lost
        };
        assert_eq!(count(7), count(7));
        let lost = count(7) as f64 / 4000.0;
        assert!((lost - 0.25).abs() < 0.03, "{lost}");
    }
}
