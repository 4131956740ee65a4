//! A step allocates nothing (issue 2, item 1): every plan and buffer is made when
//! the simulation is built. This test binary counts heap allocations.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use tubepump::{Scene, Simulation};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        System.realloc(ptr, layout, new_size)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn steps_allocate_nothing() {
    for name in ["fast", "circle"] {
        let mut scene = Scene::builtin(name).unwrap();
        scene.threads = 1;
        if name == "fast" {
            scene.set("mixing", "true").unwrap(); // tracers too
        }
        let mut sim = Simulation::new(scene).unwrap();
        sim.step().unwrap();
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        for _ in 0..5 {
            sim.step().unwrap();
        }
        let _ = sim.diagnostics();
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        assert_eq!(after - before, 0, "{name}: {} allocations in 5 steps", after - before);
    }
}
