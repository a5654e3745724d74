//! At a constant step the beam reuses its step operators and scratch space: once warmed up, a step
//! with wheelsets on the span and the outputs after it allocate nothing (counted by a global
//! allocator), also with contacts entering and leaving.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use vbi_structure::beam::{ContactLoad, ModalBeam, Rail, RailScratch, StepCache};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn steps_with_wheelsets_allocate_nothing() {
    let speed = 34.72;
    let offsets: Vec<f64> = (0..6).flat_map(|c| [26.6 * c as f64, 26.6 * c as f64 + 20.0]).collect();
    let mut beam = ModalBeam::new(25.0, 2.87e9 * 2.90, 2303.0, 0.02, 10);
    let (mut cache, mut scratch, mut rails) = (StepCache::default(), RailScratch::default(), Vec::<Rail>::new());
    let mut contacts: Vec<ContactLoad> = Vec::with_capacity(offsets.len());
    let h = 1e-3;
    let mut step = |k: usize, beam: &mut ModalBeam, contacts: &mut Vec<ContactLoad>| {
        let t = k as f64 * h;
        contacts.clear();
        contacts.extend(offsets.iter().map(|d| ContactLoad {
            x: speed * t - d,
            speed,
            force: [2.0e5, 10.0, 0.0],
            unsprung_mass: 2400.0,
        }));
        beam.advance(t, h, contacts, &mut cache).unwrap();
        beam.rails_and_acceleration(contacts, 12.5, &mut scratch, &mut rails)
    };
    // Warm up over the first two coaches' entries (the scratch space grows to its largest).
    for k in 0..2000 {
        step(k, &mut beam, &mut contacts);
    }
    // A step that a contact's entry or exit splits computes its parts' operators anew; any other
    // step allocates nothing.
    let split = |k: usize| {
        offsets.iter().any(|d| {
            let (x0, x1) = (speed * k as f64 * h - d, speed * (k + 1) as f64 * h - d);
            (x0 < 0.0 && x1 > 0.0) || (x0 < 25.0 && x1 > 25.0)
        })
    };
    let (mut plain, mut sum) = (0, 0.0);
    for k in 2000..3000 {
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        sum += step(k, &mut beam, &mut contacts);
        let allocations = ALLOCATIONS.load(Ordering::Relaxed) - before;
        if !split(k) {
            assert_eq!(allocations, 0, "step {k}");
            plain += 1;
        }
    }
    assert!(sum.is_finite() && plain > 990, "{plain} steps without a split");
}
