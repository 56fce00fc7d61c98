//! A cache prefetch hint, the one place the workspace allows `unsafe`.
//!
//! The surface queries are bound by memory latency: a hull's vertices read the query nodes
//! of three cascades (6 MB at N = 256, three times a core's L2), each vertex other lines
//! than the last. Asking for a batch's lines before reading them lets the misses overlap;
//! a plain load cannot stand in, as it must complete before the instructions after it
//! retire. `std` has no safe prefetch (`core::intrinsics::prefetch_read_data` is
//! unstable), and `_mm_prefetch` is an `unsafe` intrinsic.

/// Hints that `value`'s cache line will be read soon (into every cache level). No effect on
/// what any program computes; a no-op off x86-64.
#[inline(always)]
#[allow(unsafe_code)]
pub(crate) fn prefetch<T>(value: &T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: PREFETCHT0 is a hint. It reads no memory into the program, never faults (on
    // any address), and the pointer comes from a live reference anyway. SSE, which it
    // needs, is part of every x86-64 CPU.
    unsafe {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        _mm_prefetch::<_MM_HINT_T0>(std::ptr::from_ref(value).cast());
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = value;
}
