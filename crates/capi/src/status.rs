//! Status codes, the thread-local message of the last error, and the guard that keeps Rust
//! panics from crossing the C boundary.

use core::fmt::{self, Write};
use std::cell::RefCell;
use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// What a call of the library did. Every function that can fail returns one; on anything
/// but `SSLPLAN_OK`, `sslplan_last_error` gives the message (on the same thread) and no
/// output was written unless the function says otherwise.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum sslplan_status {
    /// Success.
    SSLPLAN_OK = 0,
    /// A required pointer argument is NULL.
    SSLPLAN_ERROR_NULL_POINTER = 1,
    /// A number is NaN, infinite or out of range, a limit is not > 0, a code (team,
    /// division, score, ...) is unknown, or a trajectory struct was not filled by its
    /// `_new` function.
    SSLPLAN_ERROR_INVALID_ARGUMENT = 2,
    /// An array length does not match (too small an output buffer, too many entries).
    SSLPLAN_ERROR_SIZE = 3,
    /// A bug in sslplan (a Rust panic, caught at the boundary); please report it with
    /// the message.
    SSLPLAN_ERROR_INTERNAL = 4,
    /// In a plan only: the robot has no plan this frame (not seen, requested twice, the
    /// game is halted) and must stop.
    SSLPLAN_ERROR_NO_PLAN = 5,
}

pub use sslplan_status::*;

/// A failed call: the status; its message is already in the thread-local buffer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Failure(pub(crate) sslplan_status);

/// Longest message kept (bytes); longer ones are cut at a character boundary.
const MESSAGE_CAPACITY: usize = 512;

/// The last error of this thread: the failing function and its message. A fixed buffer,
/// so that setting an error allocates nothing and the thread local needs no destructor.
struct LastError {
    function: &'static str,
    len: usize,
    buf: [u8; MESSAGE_CAPACITY],
}

impl Write for LastError {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let room = MESSAGE_CAPACITY - self.len;
        let mut take = s.len().min(room);
        while !s.is_char_boundary(take) {
            take -= 1;
        }
        self.buf[self.len..self.len + take].copy_from_slice(&s.as_bytes()[..take]);
        self.len += take;
        Ok(())
    }
}

thread_local! {
    static LAST_ERROR: RefCell<LastError> = const {
        RefCell::new(LastError { function: "", len: 0, buf: [0; MESSAGE_CAPACITY] })
    };
}

/// Records `status` with the message `args` as this thread's last error.
pub(crate) fn fail(status: sslplan_status, args: fmt::Arguments<'_>) -> Failure {
    LAST_ERROR.with(|e| {
        if let Ok(mut e) = e.try_borrow_mut() {
            e.len = 0;
            // Writing into the fixed buffer cannot fail; a failing Display is cut short.
            let _ = e.write_fmt(args);
        }
    });
    Failure(status)
}

/// A NULL pointer argument `name`.
pub(crate) fn null(name: &str) -> Failure {
    fail(
        SSLPLAN_ERROR_NULL_POINTER,
        format_args!("{name} is a null pointer"),
    )
}

/// An invalid argument, with the reason.
pub(crate) fn invalid(args: fmt::Arguments<'_>) -> Failure {
    fail(SSLPLAN_ERROR_INVALID_ARGUMENT, args)
}

impl From<sslplan_trajectory::TrajError> for Failure {
    fn from(e: sslplan_trajectory::TrajError) -> Self {
        invalid(format_args!("{e}"))
    }
}

impl From<sslplan_passing::RatingError> for Failure {
    fn from(e: sslplan_passing::RatingError) -> Self {
        invalid(format_args!("{e}"))
    }
}

/// Runs the body of the exported function `function`: its status, with a panic turned
/// into `SSLPLAN_ERROR_INTERNAL` and the failing function recorded for the message.
#[inline]
pub(crate) fn guard(
    function: &'static str,
    body: impl FnOnce() -> Result<(), Failure>,
) -> sslplan_status {
    let status = match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => return SSLPLAN_OK,
        Ok(Err(Failure(status))) => status,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .copied()
                .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
                .unwrap_or("unknown panic");
            fail(
                SSLPLAN_ERROR_INTERNAL,
                format_args!("internal error (a bug, please report): {what}"),
            )
            .0
        }
    };
    LAST_ERROR.with(|e| {
        if let Ok(mut e) = e.try_borrow_mut() {
            e.function = function;
        }
    });
    status
}

/// Copies the message of the last failed call on this thread, as `"function: message"`,
/// into `buf` (at most `len - 1` bytes and a terminating NUL; nothing when `buf` is NULL
/// or `len` is 0) and returns the full message length in bytes without the NUL, so a
/// return value `>= len` means it was cut. Returns 0 when no call on this thread has
/// failed yet. A successful call does not clear the message.
///
/// Thread safety: any thread; each thread has its own last error.
///
/// # Safety
/// `buf` is NULL or points to at least `len` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn sslplan_last_error(buf: *mut c_char, len: usize) -> usize {
    let copied = catch_unwind(AssertUnwindSafe(|| {
        LAST_ERROR.with(|e| {
            let Ok(e) = e.try_borrow() else { return 0 };
            if e.len == 0 {
                return 0;
            }
            let parts = [e.function.as_bytes(), b": ", &e.buf[..e.len]];
            let total: usize = parts.iter().map(|p| p.len()).sum();
            if !buf.is_null() && len > 0 {
                let mut at = 0;
                for part in parts {
                    let take = part.len().min(len - 1 - at);
                    // SAFETY: `at + take <= len - 1` bytes of `buf` are writable.
                    unsafe {
                        core::ptr::copy_nonoverlapping(part.as_ptr(), buf.add(at).cast(), take)
                    };
                    at += take;
                }
                // SAFETY: `at <= len - 1`.
                unsafe { *buf.add(at) = 0 };
            }
            total
        })
    }));
    copied.unwrap_or(0)
}

/// The name of a status code, for example `"SSLPLAN_ERROR_SIZE"`; `"unknown status"` for
/// a value that is none of them. The string is static (never free it).
///
/// Thread safety: any thread.
#[no_mangle]
pub extern "C" fn sslplan_status_name(status: i32) -> *const c_char {
    let name: &'static [u8] = match status {
        0 => b"SSLPLAN_OK\0",
        1 => b"SSLPLAN_ERROR_NULL_POINTER\0",
        2 => b"SSLPLAN_ERROR_INVALID_ARGUMENT\0",
        3 => b"SSLPLAN_ERROR_SIZE\0",
        4 => b"SSLPLAN_ERROR_INTERNAL\0",
        5 => b"SSLPLAN_ERROR_NO_PLAN\0",
        _ => b"unknown status\0",
    };
    name.as_ptr().cast()
}

/// Reads `*p`, or fails with a null-pointer error naming `name`.
///
/// # Safety
/// `p` is NULL or valid for reads of a `T`.
#[inline]
pub(crate) unsafe fn read<'a, T>(p: *const T, name: &str) -> Result<&'a T, Failure> {
    // SAFETY: the caller guarantees validity when non-null.
    unsafe { p.as_ref() }.ok_or_else(|| null(name))
}

/// The slice `p[0..n]` (empty for `n == 0`, where `p` may be NULL).
///
/// # Safety
/// `p` is NULL or valid for reads of `n` values of `T`.
#[inline]
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize, name: &str) -> Result<&'a [T], Failure> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(null(name));
    }
    if n > isize::MAX as usize / core::mem::size_of::<T>().max(1) {
        return Err(fail(
            SSLPLAN_ERROR_SIZE,
            format_args!("{name}: {n} entries is absurd"),
        ));
    }
    // SAFETY: non-null, valid for `n` reads by the caller's guarantee.
    Ok(unsafe { core::slice::from_raw_parts(p, n) })
}

/// An output array of the caller: `n` writable slots, written one by one (the memory may
/// be uninitialized, so no Rust reference to it is made).
pub(crate) struct Out<T> {
    p: *mut T,
    n: usize,
}

impl<T> Out<T> {
    /// The output array `p[0..n]` (`p` may be NULL for `n == 0`).
    ///
    /// # Safety
    /// `p` is NULL or valid for writes of `n` values of `T`, not read by anyone else during
    /// the call.
    #[inline]
    pub(crate) unsafe fn new(p: *mut T, n: usize, name: &str) -> Result<Self, Failure> {
        if n > 0 && p.is_null() {
            return Err(null(name));
        }
        Ok(Out { p, n })
    }

    /// Number of slots.
    #[inline]
    pub(crate) fn len(&self) -> usize {
        self.n
    }

    /// Writes slot `i` (a bug if out of range: panics, caught by the guard).
    #[inline]
    pub(crate) fn write(&mut self, i: usize, value: T) {
        assert!(i < self.n, "output index {i} out of {}", self.n);
        // SAFETY: `i < n` slots are writable (constructor's contract).
        unsafe { self.p.add(i).write(value) }
    }
}

/// Writes `value` to the output pointer `p`, or fails naming `name` when it is NULL.
///
/// # Safety
/// `p` is NULL or valid for a write of a `T`.
#[inline]
pub(crate) unsafe fn write<T>(p: *mut T, name: &str, value: T) -> Result<(), Failure> {
    if p.is_null() {
        return Err(null(name));
    }
    // SAFETY: non-null and writable by the caller's guarantee.
    unsafe { p.write(value) };
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message() -> String {
        let mut buf = [0u8; MESSAGE_CAPACITY + 64];
        let n = unsafe { sslplan_last_error(buf.as_mut_ptr().cast(), buf.len()) };
        String::from_utf8(buf[..n].to_vec()).unwrap()
    }

    #[test]
    fn a_panic_becomes_an_internal_error_with_its_message() {
        let st = guard("sslplan_test", || panic!("boom {}", 7));
        assert_eq!(st, SSLPLAN_ERROR_INTERNAL);
        assert_eq!(
            message(),
            "sslplan_test: internal error (a bug, please report): boom 7"
        );
        let st = guard("sslplan_test2", || panic!("static"));
        assert_eq!(st, SSLPLAN_ERROR_INTERNAL);
        assert!(message().ends_with(": static"));
    }

    #[test]
    fn long_messages_are_cut_at_a_character_boundary() {
        let long = "\u{e9}".repeat(MESSAGE_CAPACITY); // 2 bytes each
        let st = guard("f", || Err(invalid(format_args!("x{long}"))));
        assert_eq!(st, SSLPLAN_ERROR_INVALID_ARGUMENT);
        let m = message();
        // "f: " + "x" + as many whole two-byte characters as fit in the capacity.
        assert_eq!(m.len(), 3 + 1 + 2 * ((MESSAGE_CAPACITY - 1) / 2));
        assert!(m.starts_with("f: x\u{e9}"));
    }

    #[test]
    fn success_keeps_the_last_message() {
        let _ = guard("failing", || Err(null("p")));
        assert_eq!(guard("ok", || Ok(())), SSLPLAN_OK);
        assert_eq!(message(), "failing: p is a null pointer");
    }
}
