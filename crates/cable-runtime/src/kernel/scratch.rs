//! Scratch memory for the O(n) recursion, kept per thread: the generated
//! models and `DynamicCable` borrow it on every `accelerations` call instead
//! of allocating or zeroing arrays (zeroing six arrays of `n + 1` values cost
//! the generated model 4 % at n = 320), so that an integrator's loop
//! allocates nothing after its first step.

use std::cell::RefCell;

thread_local! {
    static SCRATCH: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
}

/// Runs `f` on `len` values of scratch. They are not cleared: `f` must write
/// every value before it reads it, as the recursion does. Re-entered (or while
/// the thread's buffer is out), it falls back to a fresh buffer.
pub fn with<R>(len: usize, f: impl FnOnce(&mut [f64]) -> R) -> R {
    SCRATCH.with(|cell| match cell.try_borrow_mut() {
        Ok(mut buf) => {
            if buf.len() < len {
                buf.resize(len, 0.0);
            }
            f(&mut buf[..len])
        }
        Err(_) => f(&mut vec![0.0; len]),
    })
}

#[cfg(test)]
mod tests {
    use super::with;

    #[test]
    fn nested_use_gets_its_own_buffer() {
        let total = with(4, |outer| {
            outer.copy_from_slice(&[1.0, 2.0, 3.0, 4.0]);
            let inner = with(2, |inner| {
                inner.fill(10.0);
                inner.iter().sum::<f64>()
            });
            inner + outer.iter().sum::<f64>()
        });
        assert_eq!(total, 30.0);
        // The buffer is kept and grown, never shrunk.
        assert_eq!(with(8, |b| b.len()), 8);
        assert_eq!(with(3, |b| b.len()), 3);
    }
}
