//! The random draws of the training epochs, made ahead of the training loop on a second
//! thread.
//!
//! After initialisation a training run consumes its ChaCha8 stream in a fixed order: for each
//! epoch a shuffle of the training rows, then for each batch of that order one standard
//! normal variate (`rand_distr::StandardNormal`, `f64`) per sample and noisy column. Drawing
//! them costs about a quarter of an epoch on one core. The loop only needs the values in
//! that order, so a producer thread draws them while the loop computes and hands over each
//! epoch's row order and each batch's noise through a bounded channel (noise buffers come
//! back for reuse). The values are exactly those drawn inline, whatever the timing of the
//! two threads; if the thread cannot be started they are drawn inline.

use std::sync::mpsc::{Receiver, Sender, SyncSender, channel, sync_channel};
use std::thread::{Builder, Scope};

use rand::RngExt;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use crate::error::NetError;

/// Batches the producer may run ahead of the loop (each a few hundred KB of noise).
const AHEAD: usize = 4;

/// One item of the stream.
pub(crate) enum Draw {
    /// The training rows in this epoch's order.
    Order(Vec<usize>),
    /// Noise of the next batch, `batch × per_sample` variates, sample by sample.
    Noise(Vec<f64>),
}

/// Makes the draws in stream order.
#[derive(Clone)]
pub(crate) struct Producer {
    rng: ChaCha8Rng,
    rows: Vec<usize>,
    batch: usize,
    per_sample: usize,
    epochs_left: usize,
    /// Rows of the current epoch already handed out as batches.
    done: usize,
}

impl Producer {
    /// Draws for `epochs` epochs over `rows` (shuffled in place each epoch, as the loop used
    /// to do), in batches of `batch` rows, `per_sample` variates per row.
    pub(crate) fn new(
        rng: ChaCha8Rng,
        rows: Vec<usize>,
        batch: usize,
        per_sample: usize,
        epochs: usize,
    ) -> Self {
        Producer {
            done: rows.len(),
            rng,
            rows,
            batch: batch.max(1),
            per_sample,
            epochs_left: epochs,
        }
    }

    /// The next draw, `None` after the last batch of the last epoch. `spare` is reused for
    /// the noise.
    fn next(&mut self, spare: Option<Vec<f64>>) -> Option<Draw> {
        if self.done >= self.rows.len() {
            if self.epochs_left == 0 {
                return None;
            }
            self.epochs_left -= 1;
            self.rows.shuffle(&mut self.rng);
            self.done = 0;
            return Some(Draw::Order(self.rows.clone()));
        }
        let nb = (self.rows.len() - self.done).min(self.batch);
        self.done += nb;
        let mut noise = spare.unwrap_or_default();
        noise.clear();
        let rng = &mut self.rng;
        noise.extend((0..nb * self.per_sample).map(|_| rng.sample::<f64, _>(StandardNormal)));
        Some(Draw::Noise(noise))
    }
}

// One per training run: the size of the inline variant does not matter.
#[allow(clippy::large_enum_variant)]
enum Source {
    Thread {
        items: Receiver<Draw>,
        spares: Sender<Vec<f64>>,
    },
    Inline {
        producer: Box<Producer>,
        spare: Option<Vec<f64>>,
    },
}

/// The consumer's end: the draws in stream order.
pub(crate) struct Draws {
    source: Source,
}

impl Draws {
    /// Starts the producer on a thread of `scope` (inline if the thread cannot be created).
    pub(crate) fn start<'scope>(scope: &'scope Scope<'scope, '_>, producer: Producer) -> Self {
        let (tx, items) = sync_channel(AHEAD);
        let (spares, spare_rx) = channel();
        let fallback = producer.clone();
        let spawned = Builder::new()
            .name("training-draws".into())
            .spawn_scoped(scope, move || produce(producer, &tx, &spare_rx));
        let source = match spawned {
            Ok(_) => Source::Thread { items, spares },
            Err(_) => Source::Inline {
                producer: Box::new(fallback),
                spare: None,
            },
        };
        Draws { source }
    }

    /// The next draw.
    pub(crate) fn next(&mut self) -> Result<Draw, NetError> {
        let item = match &mut self.source {
            Source::Thread { items, .. } => items.recv().ok(),
            Source::Inline { producer, spare } => producer.next(spare.take()),
        };
        item.ok_or_else(|| NetError::Internal {
            reason: "the stream of training draws ended early".into(),
        })
    }

    /// Hands a used noise buffer back for reuse.
    pub(crate) fn recycle(&mut self, noise: Vec<f64>) {
        match &mut self.source {
            // If the producer has finished, the buffer is simply dropped.
            Source::Thread { spares, .. } => {
                let _ = spares.send(noise);
            }
            Source::Inline { spare, .. } => *spare = Some(noise),
        }
    }
}

/// The producer thread: draws until the stream ends or the loop hangs up.
fn produce(mut producer: Producer, items: &SyncSender<Draw>, spares: &Receiver<Vec<f64>>) {
    while let Some(item) = producer.next(spares.try_recv().ok()) {
        if items.send(item).is_err() {
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

    use rand::SeedableRng;

    use super::*;

    /// The stream handed over by the thread is the stream the training loop used to draw
    /// inline: per epoch, shuffle the rows in place, then per batch and sample the variates.
    #[test]
    fn thread_hands_over_the_inline_stream() {
        let (rows, batch, per_sample, epochs) = ((0..23).collect::<Vec<usize>>(), 5, 3, 4);
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let mut expected = Vec::new();
        let mut order = rows.clone();
        for _ in 0..epochs {
            order.shuffle(&mut rng);
            expected.push(order.iter().map(|&r| r as u64).collect::<Vec<_>>());
            for chunk in order.chunks(batch) {
                expected.push(
                    (0..chunk.len() * per_sample)
                        .map(|_| rng.sample::<f64, _>(StandardNormal).to_bits())
                        .collect(),
                );
            }
        }
        let producer = Producer::new(
            ChaCha8Rng::seed_from_u64(9),
            rows,
            batch,
            per_sample,
            epochs,
        );
        let got = std::thread::scope(|scope| {
            let mut draws = Draws::start(scope, producer);
            let mut got = Vec::new();
            for _ in 0..expected.len() {
                match draws.next().unwrap() {
                    Draw::Order(o) => got.push(o.iter().map(|&r| r as u64).collect::<Vec<_>>()),
                    Draw::Noise(n) => {
                        got.push(n.iter().map(|v| v.to_bits()).collect());
                        draws.recycle(n);
                    }
                }
            }
            assert!(
                draws.next().is_err(),
                "the stream ends after the last epoch"
            );
            got
        });
        assert_eq!(got, expected);
    }
}
