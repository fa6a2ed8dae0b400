//! The passthrough of kinematic studies as a plug-in.

use wmr_controllers::Passthrough;

crate::law_plugin!(DynamicLaw -> DynamicController, Passthrough, "passthrough",
    "u = nu_c for a velocity-input plant (perfect velocity tracking)",
    "passthrough" => Passthrough {});
