//! Where in a scenario file a plug-in section fails to load.
//!
//! typetag reads a plug-in's table (`[plant]`, `[dynamic]`, `[[disturbances]]`...) into a
//! buffer before the plug-in's type sees it, and serde does the same for a nested tagged
//! table (`[dynamic.law]`), so the parser's error names only the section's header. After
//! such a parse has failed (never on the way of a file that loads), each plug-in section is
//! read again as its registered type (the catalog's
//! [`PluginInfo::locate`](crate::catalog::PluginInfo::locate), which
//! [`register_plugin!`](crate::register_plugin) provides) through a deserializer over the
//! spanned document that keeps the path of the field and the position of every value:
//! `plant.actual.mass` at line 12, `dynamic.switching.eps[1]` at line 20.

mod fault;
pub(crate) mod located;
mod node;
mod section;
mod words;

pub use located::Located;
pub use section::{as_type, plugin_section};
