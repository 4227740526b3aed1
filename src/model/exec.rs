//! How the per-point stages run: one point after the other, or (the `parallel` feature) on
//! rayon's threads, with the same bits.

/// How the per-point stages run: one point after the other, or (the `parallel` feature) on
/// rayon's threads. Either way each point's result is the same function of the same inputs,
/// written back in point order, so both give the same bits.
pub(crate) trait Exec<S: ?Sized> {
    const PARALLEL: bool;
    /// `out[i] = f(surface, i)` for i in 0..n.
    fn map<T: Send, F: Fn(&S, usize) -> T + Sync + Send>(
        surface: &S,
        n: usize,
        out: &mut Vec<T>,
        f: F,
    );
}

pub(crate) struct Serial;

impl<S: ?Sized> Exec<S> for Serial {
    const PARALLEL: bool = false;
    fn map<T: Send, F: Fn(&S, usize) -> T + Sync + Send>(
        surface: &S,
        n: usize,
        out: &mut Vec<T>,
        f: F,
    ) {
        out.clear();
        out.extend((0..n).map(|i| f(surface, i)));
    }
}

#[cfg(feature = "parallel")]
pub(crate) struct Parallel;

#[cfg(feature = "parallel")]
impl<S: ?Sized + Sync> Exec<S> for Parallel {
    const PARALLEL: bool = true;
    fn map<T: Send, F: Fn(&S, usize) -> T + Sync + Send>(
        surface: &S,
        n: usize,
        out: &mut Vec<T>,
        f: F,
    ) {
        use rayon::prelude::*;
        // About eight pieces per thread: coarse enough that the splitting costs nothing next
        // to the work, fine enough to even out points that cost more (more rays). A fixed
        // piece size would leave a few large items (the volume sums' chunks) on one thread.
        let piece = (n / (8 * rayon::current_num_threads())).max(1);
        (0..n)
            .into_par_iter()
            .with_min_len(piece)
            .map(|i| f(surface, i))
            .collect_into_vec(out);
    }
}
