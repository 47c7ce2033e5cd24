//! Small fuzz campaigns run by `cargo test`, each from a fixed generator
//! state (every run tries the same inputs):
//! - the dump and the contact readers, on well-formed files mutated by
//!   truncation, deleted, repeated and swapped lines, tokens replaced by
//!   non-numbers, NaN, infinities, negative and huge counts, and renamed
//!   columns: every input gives rows that keep the readers' promises or an
//!   error that names the line, without a panic and without an allocation
//!   out of proportion to the input;
//! - the analysis of frames with tiny to huge radii and velocities, open
//!   and periodic, one or two frames: a result whose written tables hold
//!   no NaN or infinity (or that the command refuses as overflowing), or an
//!   error, never a panic.

use crate::contacts::{self, tests::LOCAL};
use crate::dump::{parse, tests::TWO, Frame};
use crate::host::{self, HostOptions, MinForce};
use dem2d::geom::Vec2;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// The system allocator, recording the largest single request made on a
/// thread while that thread is being measured.
struct Measured;

thread_local! {
    static ARMED: Cell<bool> = const { Cell::new(false) };
    static LARGEST: Cell<usize> = const { Cell::new(0) };
}

fn record(size: usize) {
    let _ = ARMED.try_with(|a| {
        if a.get() {
            let _ = LARGEST.try_with(|l| l.set(l.get().max(size)));
        }
    });
}

// SAFETY: every call is forwarded unchanged to the system allocator; the
// bookkeeping touches only const-initialised thread-locals (no allocation,
// no destructor).
unsafe impl GlobalAlloc for Measured {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        record(l.size());
        System.alloc(l)
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        System.dealloc(p, l)
    }
    unsafe fn alloc_zeroed(&self, l: Layout) -> *mut u8 {
        record(l.size());
        System.alloc_zeroed(l)
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, new: usize) -> *mut u8 {
        record(new);
        System.realloc(p, l, new)
    }
}

#[global_allocator]
static ALLOCATOR: Measured = Measured;

/// xorshift64*: a fixed, dependency-free generator.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const JUNK: &[&str] = &[
    "nan",
    "NaN",
    "inf",
    "-inf",
    "1e999",
    "-1",
    "0",
    "-0",
    "1e-320",
    "18446744073709551615",
    "18446744073709551616",
    "1000000000000",
    "9223372036854775807",
    "abc",
    "1.5",
    "0x10",
    "+",
    "",
    "ITEM:",
    "ITEM: TIMESTEP",
    "ITEM: ATOMS id x y radius",
    "ITEM: BOX BOUNDS xy xz yz pp pp pp",
    "é",
    "\u{0}",
    "1 2 3 4 5 6 7 8 9 10 11",
    "id",
    "radius",
    "xs",
    "pp",
];

/// A larger well-formed frame: `n` disks on a grid with velocities.
fn grid(n: usize) -> String {
    let mut t = format!(
        "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n{n}\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n-1 1\nITEM: ATOMS id x y z radius vx vy omegaz\n"
    );
    for i in 0..n {
        t += &format!(
            "{} {} {} 0 0.5 0.01 -0.02 0.1\n",
            i + 1,
            (i % 10) as f64 + 0.5,
            (i / 10) as f64 + 0.5
        );
    }
    t
}

fn mutate(rng: &mut Rng, text: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    for _ in 0..1 + rng.below(3) {
        if lines.is_empty() {
            break;
        }
        let k = rng.below(lines.len());
        match rng.below(7) {
            0 => {
                // Truncate the text at a character boundary.
                let t = lines.join("\n");
                let mut cut = rng.below(t.len() + 1);
                while !t.is_char_boundary(cut) {
                    cut -= 1;
                }
                lines = t[..cut].lines().map(String::from).collect();
            }
            1 => {
                lines.remove(k);
            }
            2 => {
                let l = lines[k].clone();
                lines.insert(k, l);
            }
            3 => {
                let j = rng.below(lines.len());
                lines.swap(k, j);
            }
            4 | 5 => {
                // Replace one token by junk.
                let mut tok: Vec<String> = lines[k].split_whitespace().map(String::from).collect();
                let junk = JUNK[rng.below(JUNK.len())].to_string();
                if tok.is_empty() {
                    tok.push(junk);
                } else {
                    let i = rng.below(tok.len());
                    tok[i] = junk;
                }
                lines[k] = tok.join(" ");
            }
            _ => {
                // Insert a junk line.
                lines.insert(k, JUNK[rng.below(JUNK.len())].to_string());
            }
        }
    }
    lines.join("\n")
}

#[test]
fn the_dump_reader_refuses_malformed_dumps_clearly() {
    let bases = [TWO.to_string(), grid(40)];
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let (mut tried, mut accepted) = (0usize, 0usize);
    for round in 0..6000 {
        let text = mutate(&mut rng, &bases[round % bases.len()]);
        tried += 1;
        ARMED.with(|a| a.set(true));
        LARGEST.with(|l| l.set(0));
        let out = std::panic::catch_unwind(|| parse(&text));
        ARMED.with(|a| a.set(false));
        let largest = LARGEST.with(|l| l.get());
        let out = out.unwrap_or_else(|_| panic!("the reader panicked on:\n{text}"));
        // Rows are 16-byte vectors and hash entries: a few times the text.
        assert!(
            largest <= 64 * text.len() + 65536,
            "an allocation of {largest} bytes for {} bytes of input:\n{text}",
            text.len()
        );
        match out {
            Ok(frames) => {
                accepted += 1;
                for f in &frames {
                    let n = f.id.len();
                    assert!(f.x.len() == n && f.radius.len() == n);
                    assert!(f.v.as_ref().map_or(true, |v| v.len() == n));
                    assert!(f.x.iter().all(|x| x.x.is_finite() && x.y.is_finite()));
                    assert!(f.radius.iter().all(|r| r.is_finite() && *r > 0.0));
                    let mut ids = f.id.clone();
                    ids.sort_unstable();
                    ids.dedup();
                    assert_eq!(ids.len(), n, "duplicate ids accepted:\n{text}");
                    assert!(f.hi.x > f.lo.x && f.hi.y > f.lo.y);
                }
            }
            Err(e) => {
                assert!(
                    e.starts_with("line ") || e.starts_with("no frames"),
                    "an error without its line: {e}\n{text}"
                );
                assert!(e.len() < 300, "a long message: {e}");
            }
        }
    }
    eprintln!("dump reader fuzz: {tried} inputs tried, {accepted} accepted, the rest refused with their line");
    assert_eq!(tried, 6000);
    assert!(accepted > 0 && accepted < tried);
}

/// `f` on `text` under the allocation measure: its result, or a failure
/// naming the input.
fn measured<T>(text: &str, f: impl FnOnce() -> T + std::panic::UnwindSafe) -> T {
    ARMED.with(|a| a.set(true));
    LARGEST.with(|l| l.set(0));
    let out = std::panic::catch_unwind(f);
    ARMED.with(|a| a.set(false));
    let largest = LARGEST.with(|l| l.get());
    let out = out.unwrap_or_else(|_| panic!("the reader panicked on:\n{text}"));
    assert!(
        largest <= 64 * text.len() + 65536,
        "an allocation of {largest} bytes for {} bytes of input:\n{text}",
        text.len()
    );
    out
}

#[test]
fn the_contact_reader_refuses_malformed_lists_clearly() {
    let mut csv = String::from("id1,id2,fn,sx,sy\n");
    for i in 0..30 {
        csv += &format!("{},{},{}.5,0,{}\n", i + 1, i + 2, i % 4, i % 3 - 1);
    }
    let bases = [LOCAL.to_string(), csv];
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    let (mut tried, mut accepted) = (0usize, 0usize);
    for round in 0..6000 {
        let text = mutate(&mut rng, &bases[round % bases.len()]);
        tried += 1;
        let out = measured(&text, || contacts::parse(&text, 10, None));
        match out {
            Ok(list) => {
                accepted += 1;
                for r in &list.rows {
                    assert!(r.force.is_finite() && r.ids[0] != r.ids[1], "{text}");
                }
            }
            Err(e) => {
                assert!(
                    e.starts_with("line ") || e.starts_with("no "),
                    "an error without its line: {e}\n{text}"
                );
                assert!(e.len() < 400, "a long message: {e}");
            }
        }
    }
    eprintln!("contact reader fuzz: {tried} inputs tried, {accepted} accepted, the rest refused with their line");
    assert!(accepted > 0 && accepted < tried);
}

/// A frame of `m x m` disks on a jittered triangular lattice in a box of
/// `scale` per disk, radii times `grow`, velocities of size `speed`.
fn random_frame(rng: &mut Rng, m: usize, grow: f64, speed: f64, periodic: bool) -> Frame {
    let mut u = || (rng.next() >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
    let h = 3f64.sqrt() / 2.0;
    let (mut x, mut r, mut v, mut w) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for j in 0..m {
        for i in 0..m {
            x.push(Vec2::new(
                i as f64 + 0.5 * (j % 2) as f64 + 0.25 + 0.02 * u(),
                (j as f64 + 0.5) * h + 0.02 * u(),
            ));
            r.push(0.5005 * grow * (1.0 + 0.05 * u()));
            v.push(Vec2::new(speed * u(), speed * u()));
            w.push(speed * u());
        }
    }
    let n = x.len();
    Frame {
        timestep: 0,
        time: None,
        line: 1,
        lo: Vec2::new(-1.0, 3.0),
        hi: Vec2::new(-1.0 + m as f64, 3.0 + m as f64 * h),
        tilt: 0.0,
        periodic: [periodic; 2],
        id: (0..n as u64).map(|k| 5 * k + 1).collect(),
        x: x.iter().map(|p| p + Vec2::new(-1.0, 3.0)).collect(),
        radius: r,
        v: Some(v),
        omega: Some(w),
        angle: None,
    }
}

#[test]
fn the_analysis_of_odd_frames_never_panics_nor_writes_non_finite_values() {
    let mut rng = Rng(0x0123_4567_89ab_cdef);
    let (mut tried, mut analysed) = (0usize, 0usize);
    let grows = [0.0001, 0.5, 0.99, 1.0, 1.01, 1.5, 3.0, 1e6];
    let speeds = [0.0, 1e-300, 1e-3, 1.0, 1e150, 1e300, 1.7e308];
    for round in 0..300 {
        let m = 2 + rng.below(7);
        let grow = grows[rng.below(grows.len())];
        let speed = speeds[rng.below(speeds.len())];
        let periodic = rng.below(3) > 0;
        let mut a = random_frame(&mut rng, m, grow, speed, periodic);
        if round % 5 == 0 {
            a.v = None;
        }
        let b = (round % 3 == 0).then(|| {
            let mut b = random_frame(&mut rng, m, grow, speed, periodic);
            b.id.reverse();
            b.x.reverse();
            b
        });
        let opts = HostOptions {
            beta: 52.0,
            cell_gradient: None,
            contacts: None,
            min_force: MinForce::Above(0.0),
        };
        tried += 1;
        let out = std::panic::catch_unwind(|| host::analyse_frames(&a, b.as_ref(), &opts))
            .unwrap_or_else(|_| panic!("the analysis panicked: m {m}, grow {grow}, speed {speed}"));
        match out {
            Ok((an, _)) => {
                if crate::analyse::finite(&an).is_ok() {
                    analysed += 1;
                    let written = [
                        crate::output::cells_csv(&an),
                        crate::output::particles_csv(&an),
                        crate::output::cell_vertices_csv(&an),
                    ];
                    for t in &written {
                        let l = t.to_lowercase();
                        assert!(
                            !l.contains("nan") && !l.contains("inf"),
                            "m {m} grow {grow} speed {speed}"
                        );
                    }
                }
            }
            Err(e) => assert!(!e.is_empty() && e.len() < 700, "{e}"),
        }
    }
    eprintln!("analysis fuzz: {tried} frames tried, {analysed} analysed, the rest refused");
    assert!(analysed > 0 && analysed < tried);
}
