//! The exported functions. Each runs its body under `catch_unwind`, checks
//! every pointer for null before it is read, and reports failure as a code
//! and a message.
#![allow(unsafe_code)]

use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

use cable_runtime::coupling::Coupled;
use cable_scenario::Scenario;

use crate::status::{
    CABLE_BAD_ARGUMENT, CABLE_BAD_SCENARIO, CABLE_OK, CABLE_PANIC, Failure, panic_message,
    truncated,
};

/// A cable coupled to the caller's vessel: made by [`cable_create`], freed by
/// [`cable_destroy`]. Opaque to C.
#[derive(Debug)]
pub struct CableCoupled {
    coupled: Coupled,
}

/// Runs `body`, turning a panic into [`CABLE_PANIC`] and any failure into
/// its code and a message in `err` (an empty one on success).
fn guard(err: *mut c_char, errlen: usize, body: impl FnOnce() -> Result<(), Failure>) -> i32 {
    let outcome = catch_unwind(AssertUnwindSafe(body))
        .unwrap_or_else(|payload| Err(Failure::new(CABLE_PANIC, panic_message(&*payload))));
    // On success the message is empty: a caller that prints `err` after
    // any call never shows an earlier call's failure.
    let (code, message) = match outcome {
        Ok(()) => (CABLE_OK, String::new()),
        Err(failure) => (failure.code, failure.message),
    };
    if !err.is_null() && errlen > 0 {
        let bytes = truncated(&message, errlen);
        // SAFETY: the caller gives `err` as `errlen` writable bytes;
        // `bytes.len() < errlen`, so the message and its NUL fit.
        unsafe {
            std::ptr::copy_nonoverlapping(bytes.as_ptr(), err.cast::<u8>(), bytes.len());
            *err.add(bytes.len()) = 0;
        }
    }
    code
}

/// The handle behind `c`, or the null-pointer failure.
fn handle<'a>(c: *const CableCoupled) -> Result<&'a CableCoupled, Failure> {
    // SAFETY: a non-null `c` is a handle from `cable_create` not yet
    // destroyed (the caller's promise), used by one thread at a time.
    unsafe { c.as_ref() }.ok_or_else(|| Failure::null("cable"))
}

fn handle_mut<'a>(c: *mut CableCoupled) -> Result<&'a mut CableCoupled, Failure> {
    // SAFETY: as in `handle`, and no other reference to it is alive.
    unsafe { c.as_mut() }.ok_or_else(|| Failure::null("cable"))
}

/// `len` doubles at `p`, which must not be null.
fn doubles<'a>(what: &str, p: *const f64, len: usize) -> Result<&'a [f64], Failure> {
    if p.is_null() {
        return Err(Failure::null(what));
    }
    // SAFETY: the caller gives `len` readable doubles at a non-null `p`.
    Ok(unsafe { std::slice::from_raw_parts(p, len) })
}

fn doubles_mut<'a>(what: &str, p: *mut f64, len: usize) -> Result<&'a mut [f64], Failure> {
    if p.is_null() {
        return Err(Failure::null(what));
    }
    // SAFETY: the caller gives `len` writable doubles at a non-null `p`,
    // overlapping no input.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, len) })
}

/// `len` must be `expected`.
fn length(what: &str, len: usize, expected: usize) -> Result<(), Failure> {
    if len == expected {
        Ok(())
    } else {
        Err(Failure::new(
            CABLE_BAD_ARGUMENT,
            format!("`{what}` holds {len} numbers, expected {expected}"),
        ))
    }
}

/// Writes `value` into `*out`.
fn put<T>(what: &str, out: *mut T, value: T) -> Result<(), Failure> {
    if out.is_null() {
        return Err(Failure::null(what));
    }
    // SAFETY: a non-null `out` points to a writable `T` (the caller's promise).
    unsafe { out.write(value) };
    Ok(())
}

/// Creates a cable from a scenario's TOML text (the CLI's scenario files,
/// `dimensions = 2` or `3`), at `t = 0` in its initial state, with the
/// scenario's integrator, and stores its handle in `*out` (null on error).
/// The platform's own motion is not used: the hang-off moves as
/// [`cable_step`] says.
///
/// # Safety
/// `scenario_toml` is null or a NUL-terminated string; `out` is null or
/// writable; `err` is null or `errlen` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn cable_create(
    scenario_toml: *const c_char,
    out: *mut *mut CableCoupled,
    err: *mut c_char,
    errlen: usize,
) -> i32 {
    guard(err, errlen, || {
        put("out", out, std::ptr::null_mut())?;
        if scenario_toml.is_null() {
            return Err(Failure::null("scenario_toml"));
        }
        // SAFETY: a non-null `scenario_toml` is NUL-terminated.
        let text = unsafe { CStr::from_ptr(scenario_toml) }
            .to_str()
            .map_err(|e| {
                Failure::new(
                    CABLE_BAD_SCENARIO,
                    format!("the scenario is not UTF-8: {e}"),
                )
            })?;
        let scenario = Scenario::from_toml(text, "<scenario>")
            .map_err(|e| Failure::new(CABLE_BAD_SCENARIO, e.to_string()))?;
        let coupled = scenario.coupled().map_err(|e| {
            Failure::new(
                CABLE_BAD_SCENARIO,
                format!("<scenario>: no cable to couple: {e}"),
            )
        })?;
        put(
            "out",
            out,
            Box::into_raw(Box::new(CableCoupled { coupled })),
        )
    })
}

/// Frees a cable. A null `cable` is ignored.
///
/// # Safety
/// `cable` is null or a handle from [`cable_create`] not yet destroyed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn cable_destroy(cable: *mut CableCoupled) {
    if !cable.is_null() {
        // SAFETY: `cable` came from `Box::into_raw` in `cable_create` and is
        // freed once. Dropping frees memory only and cannot unwind.
        drop(unsafe { Box::from_raw(cable) });
    }
}

/// `*out = 2` for a planar cable (vectors `[x, z]`), 3 for one in space
/// (`[x, y, z]`).
///
/// # Safety
/// `cable` is null or a live handle; `out` is null or writable; `err` is
/// null or `errlen` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn cable_dimensions(
    cable: *const CableCoupled,
    out: *mut usize,
    err: *mut c_char,
    errlen: usize,
) -> i32 {
    guard(err, errlen, || {
        let c = handle(cable)?;
        put("out", out, c.coupled.dimensions())
    })
}

/// Advances the cable from `t` to `t + dt` (s) and writes into `force` the
/// force (N) that it exerts on the vessel at `t + dt`.
///
/// `pos` (m), `vel` (m/s) and `acc` (m/s²) are the hang-off point's
/// position, velocity and acceleration at `t + dt`, world frame, `z` up,
/// origin at the hang-off's equilibrium; each, like `force`, holds `dims`
/// doubles, which must be [`cable_dimensions`]. `t` must be the cable's time
/// (the last step's `t + dt`, 0 at the start) to advance, or the last step's
/// `t` to repeat that step from its start with new kinematics (a correction
/// step). Either to rounding (a few ulps: docs/coupling.md), so that a clock
/// `k * dt` is accepted; the step then runs from the `t` given. The hang-off
/// moves over the step on the cubic through its position and velocity at
/// both ends.
///
/// # Safety
/// `cable` is null or a live handle; `pos`, `vel`, `acc` are null or `dims`
/// readable doubles, `force` null or `dims` writable ones (it may be the
/// same buffer as one of them); `err` is null or `errlen` writable bytes.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn cable_step(
    cable: *mut CableCoupled,
    t: f64,
    dt: f64,
    pos: *const f64,
    vel: *const f64,
    acc: *const f64,
    force: *mut f64,
    dims: usize,
    err: *mut c_char,
    errlen: usize,
) -> i32 {
    guard(err, errlen, || {
        let c = handle_mut(cable)?;
        length("dims", dims, c.coupled.dimensions())?;
        // Copied before `force` is borrowed, so that it may be one of them.
        let (p, v, a) = (
            doubles("pos", pos, dims)?.to_vec(),
            doubles("vel", vel, dims)?.to_vec(),
            doubles("acc", acc, dims)?.to_vec(),
        );
        let out = doubles_mut("force", force, dims)?;
        let f = c.coupled.step(t, dt, &p, &v, &a)?;
        out.copy_from_slice(&f);
        Ok(())
    })
}

/// `*out` = the number of doubles in the cable's state.
///
/// # Safety
/// `cable` is null or a live handle; `out` is null or writable; `err` is
/// null or `errlen` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn cable_state_len(
    cable: *const CableCoupled,
    out: *mut usize,
    err: *mut c_char,
    errlen: usize,
) -> i32 {
    guard(err, errlen, || {
        let c = handle(cable)?;
        put("out", out, c.coupled.state_len())
    })
}

/// Copies the cable's whole state (its time, the hang-off acceleration and
/// force at that time, and every coordinate and rate) into `state`, which
/// holds `len` = [`cable_state_len`] doubles.
///
/// # Safety
/// `state` is null or `len` writable doubles; other pointers as above.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn cable_get_state(
    cable: *const CableCoupled,
    state: *mut f64,
    len: usize,
    err: *mut c_char,
    errlen: usize,
) -> i32 {
    guard(err, errlen, || {
        let c = handle(cable)?;
        length("len", len, c.coupled.state_len())?;
        doubles_mut("state", state, len)?.copy_from_slice(&c.coupled.state());
        Ok(())
    })
}

/// Restores a state from [`cable_get_state`] (of a cable made from the same
/// scenario) exactly.
///
/// # Safety
/// `state` is null or `len` readable doubles; other pointers as above.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn cable_set_state(
    cable: *mut CableCoupled,
    state: *const f64,
    len: usize,
    err: *mut c_char,
    errlen: usize,
) -> i32 {
    guard(err, errlen, || {
        let c = handle_mut(cable)?;
        let s = doubles("state", state, len)?;
        Ok(c.coupled.set_state(s)?)
    })
}

/// Writes the fairlead's quasi-static stiffness `K = −∂F/∂P` (N/m) at the
/// hang-off's present position into `out`, `dims × dims` doubles, row-major
/// (`len` must be `dims²`).
///
/// # Safety
/// `out` is null or `len` writable doubles; other pointers as above.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn cable_stiffness(
    cable: *const CableCoupled,
    out: *mut f64,
    len: usize,
    err: *mut c_char,
    errlen: usize,
) -> i32 {
    guard(err, errlen, || matrix(cable, out, len, Coupled::stiffness))
}

/// Writes the line's damping at the hang-off `B = −∂F/∂Ṗ` (N s/m) at the
/// present state into `out`, like [`cable_stiffness`].
///
/// # Safety
/// As [`cable_stiffness`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn cable_damping(
    cable: *const CableCoupled,
    out: *mut f64,
    len: usize,
    err: *mut c_char,
    errlen: usize,
) -> i32 {
    guard(err, errlen, || matrix(cable, out, len, Coupled::damping))
}

type Matrix = fn(&Coupled) -> Result<Vec<f64>, cable_runtime::coupling::CouplingError>;

fn matrix(
    cable: *const CableCoupled,
    out: *mut f64,
    len: usize,
    of: Matrix,
) -> Result<(), Failure> {
    let c = handle(cable)?;
    let d = c.coupled.dimensions();
    length("len", len, d * d)?;
    let out = doubles_mut("out", out, len)?;
    out.copy_from_slice(&of(&c.coupled)?);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A panic inside an entry becomes `CABLE_PANIC` and its message.
    #[test]
    fn a_panic_is_a_code_and_a_message() {
        let mut buf = [0 as c_char; 64];
        let code = guard(buf.as_mut_ptr(), buf.len(), || panic!("forced"));
        assert_eq!(code, CABLE_PANIC);
        // SAFETY: `guard` NUL-terminated the message inside `buf`.
        let msg = unsafe { CStr::from_ptr(buf.as_ptr()) }.to_str().unwrap();
        assert!(msg.starts_with("internal error") && msg.len() < 64, "{msg}");
        assert!(msg.contains("forced") || msg.len() == 63, "{msg}");
    }
}
