//! The device the GPU tests of groovers-gpu and groovers-baselines render on (included by
//! `#[path]`): where the machine has no adapter they are skipped, unless GROOVERS_REQUIRE_GPU=1
//! (CI), which makes that a failure.

use groovers_gpu::{GpuContext, GpuError};

/// The context `opened` gave, or None (the test then returns early) where there is no adapter
/// and GROOVERS_REQUIRE_GPU is not 1; any other error fails the test.
pub fn or_skip(opened: Result<GpuContext, GpuError>) -> Option<GpuContext> {
    match opened {
        Ok(c) => Some(c),
        Err(GpuError::NoAdapter(e)) => {
            assert!(
                std::env::var("GROOVERS_REQUIRE_GPU").as_deref() != Ok("1"),
                "GROOVERS_REQUIRE_GPU=1 but no adapter: {e}"
            );
            eprintln!("skipped: no adapter ({e})");
            None
        }
        Err(e) => panic!("{e}"),
    }
}
