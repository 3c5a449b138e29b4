//! The problem-file reader on arbitrary bytes, under a memory cap: every
//! input is either a problem or an error (never a panic, a hang or a
//! crash), and reading never allocates more than a fixed multiple of the
//! 1 MiB file limit, whatever the bytes. Allocations are counted per
//! thread by a global allocator, so that tests running side by side do
//! not disturb each other's counts.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::{Path, PathBuf};

use optimizer::problem::{MAX_FILE_BYTES, Problem};
use proptest::prelude::*;

/// Bytes this thread has allocated and not freed, and the peak since the
/// last reset.
struct Counting;

thread_local! {
    static LIVE: Cell<isize> = const { Cell::new(0) };
    static PEAK: Cell<isize> = const { Cell::new(0) };
}

fn account(change: isize) {
    // `try_with`: the thread's counters may already be gone while it exits.
    let _ = LIVE.try_with(|live| {
        let now = live.get() + change;
        live.set(now);
        let _ = PEAK.try_with(|peak| peak.set(peak.get().max(now)));
    });
}

// SAFETY: every call is passed on to the system allocator unchanged; the
// counting only reads and writes thread-local cells, which never allocate.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        account(layout.size() as isize);
        // SAFETY: the caller's layout contract is the system allocator's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        account(-(layout.size() as isize));
        // SAFETY: `ptr` came from `alloc` above with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        account(new_size as isize - layout.size() as isize);
        // SAFETY: as for `dealloc` and `alloc`.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// The most a read may hold at once: 128 times the file limit, 128 MiB.
/// The TOML parser holds every token of a file before it builds values,
/// about 80 bytes for each of a 1 MiB array's half a million elements:
/// the worst inputs below measured 82 MiB (an array of integers), 81 MiB
/// (of empty arrays or tables) and 79 MiB (a megabyte of `[`).
const MEMORY_CAP: isize = 128 * MAX_FILE_BYTES as isize;

/// Reads `bytes` as a problem file and returns the peak memory the read
/// held above what was live before it.
fn peak_of_reading(path: &Path, bytes: &[u8]) -> isize {
    std::fs::write(path, bytes).unwrap();
    let before = LIVE.with(Cell::get);
    PEAK.with(|peak| peak.set(before));
    let result = Problem::from_file(path);
    let peak = PEAK.with(Cell::get) - before;
    drop(result);
    peak
}

fn scratch_file(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "slungwheel-reader-fuzz-{}-{name}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join("problem.toml")
}

const EXAMPLE: &str = include_str!("../problems/container-8x8x20.toml");

/// Text just under the file limit, made of `unit` repeated after `head`.
fn filled(head: &str, unit: &str, tail: &str) -> Vec<u8> {
    let room = MAX_FILE_BYTES as usize - head.len() - tail.len();
    let mut text = head.to_owned();
    text.push_str(&unit.repeat(room / unit.len()));
    text.push_str(tail);
    text.into_bytes()
}

/// The inputs that make a TOML reader allocate most per byte, each as
/// large as the limit allows.
#[test]
fn the_worst_inputs_of_the_largest_size_stay_under_the_cap() {
    let path = scratch_file("worst");
    let many_keys: String = (0..60_000).map(|k| format!("k{k}=0\n")).collect();
    let many_tables: String = (0..40_000).map(|k| format!("[t{k}]\n")).collect();
    for (what, bytes) in [
        ("an array of integers", filled("a = [", "0,", "0]\n")),
        ("an array of empty arrays", filled("a = [", "[],", "[]]\n")),
        ("an array of empty tables", filled("a = [", "{},", "{}]\n")),
        ("a long string", filled("a = \"", "x", "\"\n")),
        ("an array of strings", filled("a = [", "\"\",", "\"\"]\n")),
        ("arrays of tables", filled("", "[[a]]\n", "")),
        ("many keys", many_keys.into_bytes()),
        ("many tables", many_tables.into_bytes()),
        ("nesting", filled("a = ", "[", "")),
        ("a comment", filled("#", "x", "\n")),
        ("zero bytes", vec![0; MAX_FILE_BYTES as usize]),
        (
            "the example, then junk",
            [EXAMPLE.as_bytes(), &[0xff; 1000]].concat(),
        ),
    ] {
        assert!(bytes.len() as u64 <= MAX_FILE_BYTES, "{what}");
        let peak = peak_of_reading(&path, &bytes);
        assert!(peak <= MEMORY_CAP, "{what}: {peak} bytes");
    }
}

/// Over the limit, only the limit (and one byte) is ever held.
#[test]
fn a_file_over_the_limit_costs_no_more_than_the_limit() {
    let path = scratch_file("over");
    let bytes = filled("a = [", "0,", "0]\n").repeat(3);
    let peak = peak_of_reading(&path, &bytes);
    assert!(peak <= 3 * MAX_FILE_BYTES as isize, "{peak} bytes");
    let before = LIVE.with(Cell::get);
    PEAK.with(|peak| peak.set(before));
    assert!(Problem::from_file(Path::new("/dev/zero")).is_err());
    let peak = PEAK.with(Cell::get) - before;
    assert!(
        peak <= 3 * MAX_FILE_BYTES as isize,
        "/dev/zero: {peak} bytes"
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Arbitrary bytes.
    #[test]
    fn arbitrary_bytes_are_a_problem_or_an_error(bytes in proptest::collection::vec(any::<u8>(), 0..4096)) {
        let path = scratch_file("bytes");
        let peak = peak_of_reading(&path, &bytes);
        prop_assert!(peak <= MEMORY_CAP);
    }

    /// The example with a stretch of it replaced by arbitrary bytes, which
    /// reaches deeper into the reader than bytes alone.
    #[test]
    fn a_damaged_example_is_a_problem_or_an_error(
        at in 0..EXAMPLE.len(),
        length in 0usize..64,
        junk in proptest::collection::vec(any::<u8>(), 0..64),
    ) {
        let path = scratch_file("damaged");
        let mut bytes = EXAMPLE.as_bytes().to_vec();
        let end = (at + length).min(bytes.len());
        bytes.splice(at..end, junk);
        let peak = peak_of_reading(&path, &bytes);
        prop_assert!(peak <= MEMORY_CAP);
    }
}
