//! A robot's random stream: ChaCha8's words (rand_chacha's [`ChaCha8Rng`], the run's generator), one
//! after another, kept four at a time.
//!
//! `ChaCha8Rng` computes four 64-byte blocks at once and keeps them, 320 bytes in all. A mind draws
//! seldom (noise picks a new heading every few cycles; the paper's robot reads a block's sixteen words
//! over a few hundred), and a swarm has thousands of minds, so a mind keeps the key, its place in the
//! stream and the next four words: 72 bytes. Each piece of four is computed by `ChaCha8Rng` itself, set
//! to that place, so the words are its words, bit for bit, whatever mix of 32- and 64-bit draws reads
//! them. (A refill computes `ChaCha8Rng`'s four blocks and keeps four words of them: over the paper's
//! room, seeds 0-9, 0.23 M instructions more than keeping a whole block, 0.05%, about three a time unit.)

use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The words a stream keeps: a quarter of a ChaCha block.
const HELD: usize = 4;

/// ChaCha8's stream for one seed and stream number, read four words at a time (see the module's text).
#[derive(Clone, Debug)]
pub struct RandomStream {
    seed: [u8; 32],
    stream: u64,
    /// The piece of [`HELD`] words the next refill reads (its first word is `piece * HELD`).
    piece: u64,
    /// The piece being read, and the next word of it (`HELD`: all read).
    words: [u32; HELD],
    next: u8,
}

impl RandomStream {
    /// The words `rng` would give from where it stands.
    pub fn new(rng: &ChaCha8Rng) -> RandomStream {
        let at = rng.get_word_pos();
        let mut s = RandomStream {
            seed: rng.get_seed(),
            stream: rng.get_stream(),
            piece: (at / HELD as u128) as u64,
            words: [0; HELD],
            next: HELD as u8,
        };
        let into_piece = (at % HELD as u128) as u8;
        if into_piece > 0 {
            s.refill();
            s.next = into_piece;
        }
        s
    }

    /// Read the next piece: `ChaCha8Rng` set to its first word.
    #[cold]
    #[inline(never)]
    fn refill(&mut self) {
        let mut r = ChaCha8Rng::from_seed(self.seed);
        r.set_stream(self.stream);
        r.set_word_pos(u128::from(self.piece) * HELD as u128);
        for w in &mut self.words {
            *w = r.next_u32();
        }
        self.piece += 1;
        self.next = 0;
    }
}

impl RngCore for RandomStream {
    #[inline]
    fn next_u32(&mut self) -> u32 {
        if self.next as usize == HELD {
            self.refill();
        }
        let w = self.words[self.next as usize];
        self.next += 1;
        w
    }

    /// Two words, the first the low half (as `ChaCha8Rng` reads them).
    #[inline]
    fn next_u64(&mut self) -> u64 {
        let lo = u64::from(self.next_u32());
        let hi = u64::from(self.next_u32());
        (hi << 32) | lo
    }

    /// Whole words, little-endian, the last one cut short (as `ChaCha8Rng` fills bytes).
    fn fill_bytes(&mut self, dst: &mut [u8]) {
        for chunk in dst.chunks_mut(4) {
            let w = self.next_u32().to_le_bytes();
            chunk.copy_from_slice(&w[..chunk.len()]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::RandomStream;
    use proptest::prelude::*;
    use rand::{Rng, RngCore, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    proptest! {
        /// Any mix of draws reads the same words as `ChaCha8Rng`, from a fresh generator or one that has
        /// already been drawn from, across the pieces', the blocks' and the four-block buffers' edges.
        #[test]
        fn the_stream_is_chacha8s(
            seed in any::<u64>(), stream in any::<u64>(), skip in 0usize..200,
            draws in prop::collection::vec(0u8..5, 1..400),
        ) {
            let mut want = ChaCha8Rng::seed_from_u64(seed);
            want.set_stream(stream);
            for _ in 0..skip {
                want.next_u32();
            }
            let mut got = RandomStream::new(&want);
            for d in draws {
                match d {
                    0 => prop_assert_eq!(got.next_u32(), want.next_u32()),
                    1 => prop_assert_eq!(got.next_u64(), want.next_u64()),
                    2 => prop_assert_eq!(got.random::<f64>().to_bits(), want.random::<f64>().to_bits()),
                    3 => prop_assert_eq!(got.random_range(0..1000usize), want.random_range(0..1000usize)),
                    _ => {
                        let (mut a, mut b) = ([0u8; 7], [0u8; 7]);
                        got.fill_bytes(&mut a);
                        want.fill_bytes(&mut b);
                        prop_assert_eq!(a, b);
                    }
                }
            }
        }
    }

    #[test]
    fn a_stream_keeps_four_words() {
        assert_eq!(std::mem::size_of::<RandomStream>(), 72);
    }
}
