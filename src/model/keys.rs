//! The key names of a robot's description, spelled once: the TOML file's tables, and the inline
//! macro's `#[joint(...)]` lists, which take the same names.

/// The keys of the file's top level.
pub const TOP: &[&str] = &[
    "name",
    "convention",
    "gravity",
    "base",
    "base_link",
    "joint",
];
/// The keys of `[base_link]`, a floating base's body.
pub const BASE_LINK: &[&str] = &["mass", "com", "inertia"];
/// The keys of a joint: a file's `[[joint]]` table, the macro's `#[joint(...)]`.
pub const JOINT: &[&str] = &[
    "type", "name", "parent", "theta", "d", "a", "alpha", "offset", "origin", "axis", "mass",
    "com", "inertia", "friction", "rotor",
];
/// The keys of a joint that only a robot file takes (a tree, non-DH joints): not the macro's.
pub const FILE_ONLY_JOINT: &[&str] = &["parent", "origin", "axis"];
/// The joint types.
pub const JOINT_TYPES: &[&str] = &["revolute", "prismatic"];
/// The DH values, which a joint given by `origin` and `axis` does not take.
pub const DH: [&str; 4] = ["theta", "d", "a", "alpha"];
/// The keys of an `origin` table.
pub const ORIGIN: &[&str] = &["xyz", "rpy"];
/// The keys of an inertia, in the order xx, yy, zz, xy, yz, xz.
pub const INERTIA: [&str; 6] = ["xx", "yy", "zz", "xy", "yz", "xz"];
/// The keys of a joint's friction.
pub const FRICTION: &[&str] = &["viscous", "coulomb"];
/// The keys of a joint's rotor.
pub const ROTOR: &[&str] = &["inertia", "gear"];
