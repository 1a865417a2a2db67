//! Factorial designs: any number of within-subject and between-subject factors,
//! fully crossed, analysed with type III sums of squares (sum-to-zero contrasts) by
//! the univariate approach to repeated measures, as `afex::aov_ez` and `car::Anova`
//! report them.
//!
//! * [`design`]: the factors, the cell layout of the data and the model terms;
//! * [`mixed`]: the within × between ANOVA ([`mixed_anova`]) with sphericity tests
//!   and corrections;
//! * [`between`]: the between-subjects ANOVA with type II or III sums of squares
//!   ([`between_anova`]) and Levene's test ([`levene_test`]);
//! * [`ancova`]: the between-subjects ANOVA with numeric covariates ([`ancova`]) and
//!   the means adjusted to the covariates' means ([`ancova_means`]);
//! * [`emmeans`]: estimated marginal means ([`marginal_means`]) and their pairwise
//!   contrasts ([`pairwise_contrasts`]) with Tukey, Holm or Bonferroni adjustment;
//! * [`univariate`]: the same under emmeans' univariate model ([`univariate_means`],
//!   [`univariate_contrasts`]: pooled strata, Satterthwaite df);
//! * `sphericity`: Mauchly's test and the ε estimates, shared with the one-way
//!   kernel [`super::rm_anova`].

pub mod ancova;
pub mod between;
mod cells;
pub mod design;
pub mod emmeans;
mod linalg;
pub mod mixed;
pub(crate) mod sphericity;
pub mod univariate;

pub use ancova::{ancova, ancova_means, Ancova, AncovaEffect};
pub use between::{between_anova, levene_test, BetweenAnova, BetweenEffect, Levene, LeveneCenter, SsType};
pub use design::{Design, Factor};
pub use emmeans::{
    marginal_means, pairwise_contrasts, EmmAdjust, EmmContrast, EmmContrasts, MarginalMean, MarginalMeans,
};
pub use mixed::{mixed_anova, FactorialEffect, MixedAnova, SphericityTest, Stratum};
pub use univariate::{univariate_contrasts, univariate_means, UnivariateMeans};
