//! A whole system: declarations, PLPs and control graphs.

use serde::{Deserialize, Serialize};

use super::graph::ControlGraph;
use super::plp::Plp;
use super::variable::{Constant, Resource, Variable};

/// A system: what the robot knows (variables, constants, resources), what its
/// components promise (PLPs) and how its scripts run them (control graphs).
///
/// Build one with [`System::builder`](crate::builder), which validates it; the
/// fields are public for tools that read or transform systems.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct System {
    /// A name for reports and exported files.
    pub name: String,
    /// What the system is.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub doc: String,
    /// State variables.
    #[serde(default)]
    pub variables: Vec<Variable>,
    /// Named constants.
    #[serde(default)]
    pub constants: Vec<Constant>,
    /// Shared resources.
    #[serde(default)]
    pub resources: Vec<Resource>,
    /// The PLPs.
    #[serde(default)]
    pub plps: Vec<Plp>,
    /// The control graphs; all start at time 0.
    #[serde(default)]
    pub graphs: Vec<ControlGraph>,
}

impl System {
    /// The variable with that name.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }
    /// The constant with that name.
    pub fn constant(&self, name: &str) -> Option<&Constant> {
        self.constants.iter().find(|c| c.name == name)
    }
    /// The PLP with that name.
    pub fn plp(&self, name: &str) -> Option<&Plp> {
        self.plps.iter().find(|p| p.name == name)
    }
    /// The control graph with that name.
    pub fn graph(&self, name: &str) -> Option<&ControlGraph> {
        self.graphs.iter().find(|g| g.name == name)
    }
    /// The resource with that name.
    pub fn resource(&self, name: &str) -> Option<&Resource> {
        self.resources.iter().find(|r| r.name == name)
    }
}
