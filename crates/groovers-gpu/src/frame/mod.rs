//! What every pipeline's frame shares, written once: the request and its images, bind-group
//! layout entries, shader and pipeline creation, the output targets, the frame loop (clears,
//! submission, timing) and the readback. The surface renderer (`crate::render`) and the
//! comparison baselines (crate `groovers-baselines`) are built from these.

mod images;
pub mod layout;
mod pipeline;
mod readback;
mod run;
mod targets;

pub use images::{Aovs, FrameImages, FrameRequest};
pub use pipeline::{
    COLOR_FORMAT, build_pipeline, color_pipeline, compute_pipeline, pipeline_layout,
    pipeline_layout_of, storage_buffer, uniform_buffer, upload_texture,
};
pub use readback::GPU_TIMEOUT;
pub use run::{
    aov_mask, begin_shading_pass, clear_to_background, draw_quad, first, run_frames, seconds,
};
pub use targets::{Targets, WIDEST_AOV_BYTES};
