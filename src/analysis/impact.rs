//! Impact states from the exact extremes of x over the analysed window.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// How the teeth meet over the analysed window (docs/model.md §1).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, ToSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum ImpactState {
    /// `x_min ≥ 1`: the teeth never separate.
    NoImpact,
    /// `−1 ≤ x_min < 1` and `x_max ≥ 1`: separation and drive-side impacts only.
    SingleSided,
    /// `x_min < −1` and `x_max ≥ 1`: impacts on the drive and the back side.
    DoubleSided,
    /// `x_max < 1`: no drive-side contact at all.
    NoDriveContact,
}

impl ImpactState {
    /// Every state, in a fixed order (legends, counts).
    pub const ALL: [ImpactState; 4] = [
        ImpactState::NoImpact,
        ImpactState::SingleSided,
        ImpactState::DoubleSided,
        ImpactState::NoDriveContact,
    ];

    /// Classifies the window whose exact extremes are `x_min`, `x_max`.
    pub fn classify(x_min: f64, x_max: f64) -> ImpactState {
        if x_max < 1.0 {
            ImpactState::NoDriveContact
        } else if x_min >= 1.0 {
            ImpactState::NoImpact
        } else if x_min >= -1.0 {
            ImpactState::SingleSided
        } else {
            ImpactState::DoubleSided
        }
    }

    /// The JSON name.
    pub fn as_str(self) -> &'static str {
        match self {
            ImpactState::NoImpact => "no-impact",
            ImpactState::SingleSided => "single-sided",
            ImpactState::DoubleSided => "double-sided",
            ImpactState::NoDriveContact => "no-drive-contact",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::ImpactState::*;
    use super::*;

    #[test]
    fn classification_follows_the_definitions() {
        assert_eq!(ImpactState::classify(1.0, 2.0), NoImpact);
        assert_eq!(ImpactState::classify(0.999, 2.0), SingleSided);
        assert_eq!(ImpactState::classify(-1.0, 1.0), SingleSided);
        assert_eq!(ImpactState::classify(-1.0001, 1.5), DoubleSided);
        assert_eq!(ImpactState::classify(-3.0, 0.99), NoDriveContact);
        assert_eq!(
            serde_json::to_string(&DoubleSided).unwrap(),
            "\"double-sided\""
        );
    }
}
