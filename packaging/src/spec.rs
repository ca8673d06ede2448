//! The list of FMUs this workspace ships, and what packaging needs to know of each.

use fmu_runtime::{Model, ModelInfo, Terminal, UnitDef, Variable, xml, xml3};

/// One FMU to package: everything the archive, its documentation and the checks need.
///
/// Later outputs (SSP archives, OSP files) are generated from the same list.
#[derive(Clone, Copy, Debug)]
pub struct FmuSpec {
    /// `modelIdentifier`: the name of the `.fmu`, of the library inside `binaries/` and of
    /// the checked-in `modelDescription/<ModelIdentifier>.xml`.
    pub model_identifier: &'static str,
    /// The Cargo package that builds the shared library (`cargo rustc -p <package> --crate-type cdylib`,
    /// see [`crate::cargo::build_libraries`]).
    pub package: &'static str,
    /// The `[lib] name` of that package: Cargo writes `lib<lib_name>.so` on Linux.
    pub lib_name: &'static str,
    /// The model's static facts.
    pub info: ModelInfo,
    /// The model's variable table.
    pub variables: fn() -> &'static [Variable],
    /// The model's unit table ([`Model::UNITS`]): where the system files look up the
    /// definitions of the units its variables use.
    pub units: &'static [UnitDef],
    /// `fmu_runtime::xml::model_description::<M>`.
    pub model_description: fn() -> String,
    /// `fmu_runtime::xml::guid::<M>`.
    pub guid: fn() -> String,
    /// The FMI 3.0 edition (`target/fmu/fmi3/<ModelIdentifier>.fmu`, its model description
    /// checked in as `modelDescription/fmi3/<ModelIdentifier>.xml`); `None`: FMI 2.0 only.
    pub fmi3: Option<Fmi3Spec>,
    /// An HTML fragment with the model's equations and conventions, included verbatim in
    /// `documentation/index.html` (empty: no such section).
    pub doc_html: &'static str,
}

/// What packaging needs of an FMU's FMI 3.0 edition, generated from the same table.
#[derive(Clone, Copy, Debug)]
pub struct Fmi3Spec {
    /// `fmu_runtime::xml3::model_description3::<M>`.
    pub model_description: fn() -> String,
    /// `fmu_runtime::xml3::instantiation_token::<M>`.
    pub instantiation_token: fn() -> String,
    /// `fmu_runtime::xml3::terminals_and_icons::<M>`: `terminalsAndIcons.xml`, if the model
    /// declares terminals.
    pub terminals_and_icons: fn() -> Option<String>,
    /// The model's terminals ([`Model::TERMINALS`]).
    pub terminals: &'static [Terminal],
}

impl Fmi3Spec {
    /// The FMI 3.0 edition of model `M`.
    pub fn of<M: Model>() -> Self {
        Fmi3Spec {
            model_description: xml3::model_description3::<M>,
            instantiation_token: xml3::instantiation_token::<M>,
            terminals_and_icons: xml3::terminals_and_icons::<M>,
            terminals: M::TERMINALS,
        }
    }
}

impl FmuSpec {
    /// The spec of model `M`, built by Cargo package `package` whose library is `lib_name`.
    pub fn of<M: Model>(package: &'static str, lib_name: &'static str, doc_html: &'static str) -> Self {
        FmuSpec {
            model_identifier: M::INFO.model_identifier,
            package,
            lib_name,
            info: M::INFO,
            variables: M::variables,
            units: M::UNITS,
            model_description: xml::model_description::<M>,
            guid: xml::guid::<M>,
            fmi3: Some(Fmi3Spec::of::<M>()),
            doc_html,
        }
    }
}

/// The FMUs of this workspace.
///
/// After a change to a variable table, run
/// `cargo run --release -p packaging -- --update-model-descriptions` to refresh the
/// checked-in copies under `modelDescription/`.
pub fn fmu_specs() -> Vec<FmuSpec> {
    vec![
        FmuSpec::of::<auv_cmg_plant::Plant>("fmu-plant", "auv_cmg_plant", auv_cmg_plant::DOC_HTML),
        FmuSpec::of::<ftceso_smc_controller::Controller>(
            "fmu-controller",
            "ftceso_smc_controller",
            ftceso_smc_controller::DOC_HTML,
        ),
    ]
}
