//! Reports: headless figures (PNG and SVG, plotters with a bundled font) of training runs
//! and sweeps ([`plots`], drawn by [`figure`]), Tacview ACMI tracks of evaluation flights
//! ([`acmi`]), and the CSV reader they share ([`table`]). (TensorBoard event files are
//! `store::tensorboard`.)

pub mod acmi;
pub mod figure;
pub mod plots;
pub mod table;
