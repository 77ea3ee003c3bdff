//! Reports: headless figures (PNG and SVG, plotters with a bundled font) of training runs
//! and sweeps ([`plots`], drawn by [`figure`]; a batch learner's curves and lineage,
//! [`batch_plots`], and its held-out grid, [`grid_plot`]), Tacview ACMI tracks of evaluation flights
//! ([`acmi`]), and the CSV reader they share ([`table`]). (TensorBoard event files are
//! `store::tensorboard`.)

pub mod acmi;
pub mod batch_plots;
pub mod figure;
pub mod grid_plot;
pub mod plots;
pub mod table;
