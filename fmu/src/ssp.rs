//! `EscLoop.ssp`: the closed loop EscController → Unicycle → Objective → EscController as an SSP
//! 1.0 package, so that an SSP master runs it from the archive alone.
//!
//! * `SystemStructure.ssd`: the three FMUs (under `resources/`), their connections, the default
//!   experiment (with the fixed step in an OSP annotation, which libcosim reads) and, per
//!   component, one parameter binding, `resources/table1/<component>.ssv`: that component's own
//!   parameters at the preset's values, in a set named `table1`.
//! * `resources/<component>.fmu`: the FMI 2.0 FMUs `esc fmu build` wrote, EscController with the
//!   description of [`loop_info`](crate::models::esc_controller::loop_info) (Table 1's start
//!   values), so that a master that applies no binding runs the default set.
//! * `resources/<set>/<component>.ssv` for each preset of [`PARAMETER_SETS`] (`table2-burger` as
//!   `table2_burger`), through the same key → variable mapping as the FMUs' start values (an
//!   infinite limit as 0).
//! * `<set>.ssd` for every other set: the same system bound to that set, with that preset's
//!   experiment (SSP's variant SSDs; libcosim loads one when given its path in an extracted copy).
//! * `resources/<set>.ssv`: every parameter of the three by its FMU name, bound by none (the
//!   binding of earlier packages, kept for their readers).
//!
//! SSP 1.0 applies *every* binding of a component, later ones over earlier ones, and ignores a
//! name the component lacks; libcosim and Ecos warn on each such name, so a binding holds only
//! its component's parameters and each SSD binds exactly one set. libcosim takes a component's
//! first binding as its default set, Ecos applies the set `init` names; both abort or warn on
//! `ssv:Enumeration` and register no FMI 2.0 Enumeration variable, so a binding gives an
//! enumeration by its Integer item alias (`law.order_item`, ...), which every master sets.

use crate::description::{escape, number};
use crate::model::{Causality, Kind, ModelInfo, Value, Variable};
use crate::models::scenario_parameters::{parameters, ITEM_ALIASES};
use esc_core::scenario::ControlMode;
use esc_core::{preset, Scenario};
use std::fmt::Write as _;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::CompressionMethod;

/// The archive's file name.
pub const FILE_NAME: &str = "EscLoop.ssp";

/// The components, named as their FMUs' model identifiers.
pub const COMPONENTS: [&str; 3] = ["EscController", "Unicycle", "Objective"];

/// `(start element, start connector, end element, end connector)`: output → input.
pub const CONNECTIONS: [(&str, &str, &str, &str); 7] = [
    ("Unicycle", "x", "Objective", "x"),
    ("Unicycle", "y", "Objective", "y"),
    ("Unicycle", "x", "EscController", "x"),
    ("Unicycle", "y", "EscController", "y"),
    ("Objective", "J", "EscController", "J"),
    ("EscController", "v", "Unicycle", "v"),
    ("EscController", "omega", "Unicycle", "omega"),
];

/// The presets shipped as parameter sets; the first is the default.
pub const PARAMETER_SETS: [&str; 3] = ["table1", "table2", "table2-burger"];

/// A fixed-step master delays the loop by up to two steps, so in continuous mode the step is a
/// fiftieth of the dither period (table1, ε = 1 ms: 2e-5 s ends 7 mm from the source at 20 s in
/// libcosim, 4e-5 s 0.3 m, 1e-4 s diverges).
const STEPS_PER_DITHER_PERIOD: f64 = 50.0;

/// ... and a sampled preset's controller samples five times per control period (table2 in
/// libcosim at 1200 s: 0.70 m from the source at 10 ms, 0.60 m at 5 ms, 0.10 m at 2 ms).
const STEPS_PER_CONTROL_PERIOD: f64 = 5.0;

const SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
const OSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";

/// The parameter set name of a preset: SSP names without `-`.
pub fn set_name(preset: &str) -> String {
    preset.replace('-', "_")
}

/// The communication step for a preset: a fifth of its control period when it is sampled
/// (EscController samples J once per step), else ε / 50.
pub fn communication_step(s: &Scenario) -> f64 {
    match s.control.mode {
        ControlMode::Sampled => 1.0 / (STEPS_PER_CONTROL_PERIOD * s.control.rate_hz),
        ControlMode::Continuous => s.law.epsilon / STEPS_PER_DITHER_PERIOD,
    }
}

fn scenario_of(name: &str) -> Scenario {
    preset(name).unwrap_or_else(|e| panic!("`{name}` is a preset: {e}"))
}

/// The components as the package holds them: EscController as [`loop_info`], whose start
/// values are the default set's (Table 1), so that an importer that applies no set (Ecos's
/// `init()`, fmpy's `simulate_ssp`) runs Table 1 as libcosim, which applies the first binding,
/// does; the others' start values are Table 1's already.
///
/// [`loop_info`]: crate::models::esc_controller::loop_info
fn components() -> Vec<ModelInfo> {
    use crate::models::{esc_controller, objective, unicycle};
    vec![esc_controller::loop_info(), unicycle::info(), objective::info()]
}

/// One parameter of a set: its name, the FMU variable's kind, the preset's value and, for an
/// enumeration's item alias, the enumeration and the item it names.
struct Parameter {
    name: &'static str,
    kind: Kind,
    value: Value,
    alias_of: Option<(&'static str, &'static str)>,
}

/// The parameters of component `info` at the values of `s`, in its table's order.
fn component_parameters(info: &ModelInfo, s: &Scenario) -> Vec<Parameter> {
    info.variables
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
        .map(|v| {
            // An item alias carries its enumeration's item number.
            let key = ITEM_ALIASES
                .iter()
                .find(|(_, alias)| *alias == v.name)
                .map(|(key, _)| *key);
            let at_preset = &parameters(s, &[key.unwrap_or(v.name)], v.value_reference)[0];
            let value = at_preset.start.expect("a parameter has a start value");
            let alias_of = match (key, at_preset.kind, value) {
                (Some(key), Kind::Enumeration(e), Value::Integer(i)) => Some((key, e.item(i).unwrap_or("?"))),
                _ => None,
            };
            Parameter {
                name: v.name,
                kind: v.kind,
                value,
                alias_of,
            }
        })
        .collect()
}

/// The parameters of every component at the values of `s`, each name once, in component order:
/// the unbound `resources/<set>.ssv` of earlier packages.
fn parameter_values(s: &Scenario) -> Vec<Parameter> {
    let mut out: Vec<Parameter> = Vec::new();
    for info in components() {
        for p in component_parameters(&info, s) {
            if !out.iter().any(|q| q.name == p.name) {
                out.push(p);
            }
        }
    }
    out
}

/// What a component's binding holds: its own parameters but the Enumerations, whose item alias
/// carries the item. libcosim and Ecos register no FMI 2.0 Enumeration variable and warn on a
/// value for one; every master sets the alias.
fn bound_parameters(info: &ModelInfo, s: &Scenario) -> Vec<Parameter> {
    component_parameters(info, s)
        .into_iter()
        .filter(|p| !matches!(p.kind, Kind::Enumeration(_)))
        .collect()
}

fn ssv_value(p: &Parameter) -> String {
    match (p.kind, p.value) {
        (Kind::Enumeration(e), Value::Integer(i)) => format!(
            "<!-- {} = \"{}\" (FMI 2.0 Enumeration {}): its item number -->\n      <ssv:Integer value=\"{i}\"/>",
            p.name,
            e.item(i).unwrap_or("?"),
            e.name
        ),
        (_, Value::Real(x)) => format!(r#"<ssv:Real value="{}"/>"#, number(x)),
        (_, Value::Integer(i)) => match p.alias_of {
            Some((key, item)) => {
                format!("<!-- {key} = \"{item}\" -->\n      <ssv:Integer value=\"{i}\"/>")
            }
            None => format!(r#"<ssv:Integer value="{i}"/>"#),
        },
        (_, Value::Boolean(b)) => format!(r#"<ssv:Boolean value="{b}"/>"#),
    }
}

/// An `ssv:ParameterSet` document named `name`.
fn ssv_document(name: &str, description: &str, parameters: &[Parameter]) -> String {
    let mut x = String::new();
    writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#).unwrap();
    writeln!(
        x,
        r#"<ssv:ParameterSet xmlns:ssv="{SSV}" version="1.0" name="{}" description="{}">"#,
        escape(name),
        escape(description)
    )
    .unwrap();
    writeln!(x, "  <ssv:Parameters>").unwrap();
    for p in parameters {
        writeln!(x, r#"    <ssv:Parameter name="{}">"#, escape(p.name)).unwrap();
        writeln!(x, "      {}", ssv_value(p)).unwrap();
        writeln!(x, "    </ssv:Parameter>").unwrap();
    }
    writeln!(x, "  </ssv:Parameters>").unwrap();
    writeln!(x, "</ssv:ParameterSet>").unwrap();
    x
}

/// `resources/<set>.ssv` for a preset: every parameter of the three FMUs, bound by no SSD (each
/// component binds its own [`component_parameter_set`]); kept for readers of earlier packages.
pub fn parameter_set(preset_name: &str) -> String {
    let description = format!(
        "esc preset `{preset_name}`: every parameter of EscController, Unicycle and Objective (not bound: each component binds resources/{}/<component>.ssv)",
        set_name(preset_name)
    );
    ssv_document(
        &set_name(preset_name),
        &description,
        &parameter_values(&scenario_of(preset_name)),
    )
}

/// Where component `id`'s binding for a preset points, relative to the SSD.
pub fn binding_source(preset_name: &str, id: &str) -> String {
    format!("resources/{}/{id}.ssv", set_name(preset_name))
}

/// [`binding_source`]'s file: the preset's values of component `id`'s own parameters, in a set
/// named as the preset (Ecos selects a set by that name across the components).
pub fn component_parameter_set(preset_name: &str, info: &ModelInfo) -> String {
    let description = format!(
        "esc preset `{preset_name}`: the parameters of {} (enumerations by their _item alias)",
        info.identifier
    );
    ssv_document(
        &set_name(preset_name),
        &description,
        &bound_parameters(info, &scenario_of(preset_name)),
    )
}

fn connector_type(v: &Variable) -> &'static str {
    match v.kind {
        Kind::Real { .. } => "<ssc:Real/>",
        Kind::Integer | Kind::Enumeration(_) => "<ssc:Integer/>",
        Kind::Boolean => "<ssc:Boolean/>",
    }
}

fn write_component(x: &mut String, info: &ModelInfo, preset_name: &str) {
    writeln!(
        x,
        r#"      <ssd:Component name="{id}" type="application/x-fmu-sharedlibrary" source="resources/{id}.fmu">"#,
        id = info.identifier
    )
    .unwrap();
    writeln!(x, "        <ssd:Connectors>").unwrap();
    for v in &info.variables {
        let kind = match v.causality {
            Causality::Input => "input",
            Causality::Output => "output",
            _ => continue,
        };
        writeln!(
            x,
            r#"          <ssd:Connector name="{}" kind="{kind}">{}</ssd:Connector>"#,
            escape(v.name),
            connector_type(v)
        )
        .unwrap();
    }
    writeln!(x, "        </ssd:Connectors>").unwrap();
    writeln!(x, "        <ssd:ParameterBindings>").unwrap();
    writeln!(
        x,
        r#"          <ssd:ParameterBinding source="{}"/>"#,
        binding_source(preset_name, info.identifier)
    )
    .unwrap();
    writeln!(x, "        </ssd:ParameterBindings>").unwrap();
    writeln!(x, "      </ssd:Component>").unwrap();
}

fn write_default_experiment(x: &mut String, s: &Scenario) {
    writeln!(
        x,
        r#"  <ssd:DefaultExperiment startTime="0.0" stopTime="{}">"#,
        number(s.sim.t_end)
    )
    .unwrap();
    writeln!(x, "    <ssd:Annotations>").unwrap();
    writeln!(x, r#"      <ssc:Annotation type="com.opensimulationplatform">"#).unwrap();
    writeln!(x, "        <osp:Algorithm>").unwrap();
    writeln!(
        x,
        r#"          <osp:FixedStepAlgorithm baseStepSize="{}"/>"#,
        number(communication_step(s))
    )
    .unwrap();
    writeln!(x, "        </osp:Algorithm>").unwrap();
    writeln!(x, "      </ssc:Annotation>").unwrap();
    writeln!(x, "    </ssd:Annotations>").unwrap();
    writeln!(x, "  </ssd:DefaultExperiment>").unwrap();
}

/// A `SystemStructure.ssd` (or variant) of the loop bound to the parameter set of `preset_name`.
pub fn system_structure(preset_name: &str) -> String {
    let s = scenario_of(preset_name);
    let set = set_name(preset_name);
    let mut x = String::new();
    writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#).unwrap();
    writeln!(
        x,
        r#"<ssd:SystemStructureDescription xmlns:ssd="{SSD}" xmlns:ssc="{SSC}" xmlns:ssv="{SSV}" xmlns:osp="{OSP}" version="1.0" name="EscLoop" description="ESC source seeking: EscController, Unicycle and Objective in closed loop, parameter set {set}" generationTool="esc-fmu">"#
    )
    .unwrap();
    writeln!(
        x,
        r#"  <ssd:System name="EscLoop" description="The robot seeks the minimum of J; preset `{}`">"#,
        escape(preset_name)
    )
    .unwrap();
    writeln!(x, "    <ssd:Elements>").unwrap();
    for info in components() {
        write_component(&mut x, &info, preset_name);
    }
    writeln!(x, "    </ssd:Elements>").unwrap();
    writeln!(x, "    <ssd:Connections>").unwrap();
    for (start, start_connector, end, end_connector) in CONNECTIONS {
        writeln!(
            x,
            r#"      <ssd:Connection startElement="{start}" startConnector="{start_connector}" endElement="{end}" endConnector="{end_connector}"/>"#
        )
        .unwrap();
    }
    writeln!(x, "    </ssd:Connections>").unwrap();
    writeln!(x, "  </ssd:System>").unwrap();
    write_default_experiment(&mut x, &s);
    writeln!(x, "</ssd:SystemStructureDescription>").unwrap();
    x
}

/// Every file of the archive but the FMUs: `(name, text)`.
pub fn descriptions() -> Vec<(String, String)> {
    let mut files = vec![(
        "SystemStructure.ssd".to_string(),
        system_structure(PARAMETER_SETS[0]),
    )];
    for name in &PARAMETER_SETS[1..] {
        files.push((format!("{}.ssd", set_name(name)), system_structure(name)));
    }
    for name in PARAMETER_SETS {
        files.push((format!("resources/{}.ssv", set_name(name)), parameter_set(name)));
        for info in components() {
            files.push((
                binding_source(name, info.identifier),
                component_parameter_set(name, &info),
            ));
        }
    }
    files
}

fn read_component(fmu_dir: &Path, id: &str) -> io::Result<Vec<u8>> {
    let path = fmu_dir.join(format!("{id}.fmu"));
    std::fs::read(&path).map_err(|e| {
        io::Error::new(
            e.kind(),
            format!(
                "cannot read {}: {e} (write the FMUs first with `esc fmu build`)",
                path.display()
            ),
        )
    })
}

/// The entries of an FMU that describe its model, and so differ between the standalone
/// EscController and the package's.
const DESCRIBING: [&str; 2] = ["modelDescription.xml", "documentation/index.html"];

/// `fmu` (an archive) with its [`DESCRIBING`] entries replaced by `replacements` (in that
/// order), every other entry copied as it is.
fn with_description(fmu: &[u8], replacements: [&str; 2]) -> io::Result<Vec<u8>> {
    let mut archive = zip::ZipArchive::new(io::Cursor::new(fmu)).map_err(io::Error::other)?;
    let mut out = zip::ZipWriter::new(io::Cursor::new(Vec::new()));
    for i in 0..archive.len() {
        let entry = archive.by_index_raw(i).map_err(io::Error::other)?;
        let name = entry.name().to_string();
        if let Some(k) = DESCRIBING.iter().position(|d| *d == name) {
            let options = SimpleFileOptions::default()
                .compression_method(CompressionMethod::Deflated)
                .unix_permissions(0o644);
            drop(entry);
            out.start_file(name, options).map_err(io::Error::other)?;
            out.write_all(replacements[k].as_bytes())?;
        } else {
            out.raw_copy_file(entry).map_err(io::Error::other)?;
        }
    }
    Ok(out.finish().map_err(io::Error::other)?.into_inner())
}

/// The FMU of component `info` as the package holds it: the one in `fmu_dir` with `info`'s
/// description and documentation (the same library and files).
fn packaged_component(fmu_dir: &Path, info: &ModelInfo) -> io::Result<Vec<u8>> {
    let fmu = read_component(fmu_dir, info.identifier)?;
    let version = crate::cosimulation::Version::Fmi2;
    with_description(
        &fmu,
        [
            &crate::package::description_of(info, version),
            &crate::description::documentation(info, version),
        ],
    )
}

/// Writes `EscLoop.ssp` into `fmu_dir` around the component FMUs already there.
pub fn write_loop(fmu_dir: &Path) -> io::Result<PathBuf> {
    let fmus = components()
        .iter()
        .map(|info| {
            Ok((
                format!("resources/{}.fmu", info.identifier),
                packaged_component(fmu_dir, info)?,
            ))
        })
        .collect::<io::Result<Vec<_>>>()?;
    let path = fmu_dir.join(FILE_NAME);
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&path)?);
    let text = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let stored = text.compression_method(CompressionMethod::Stored);
    for (name, contents) in descriptions() {
        zip.start_file(name, text).map_err(io::Error::other)?;
        zip.write_all(contents.as_bytes())?;
    }
    for (name, bytes) in fmus {
        zip.start_file(name, stored).map_err(io::Error::other)?;
        zip.write_all(&bytes)?;
    }
    zip.finish().map_err(io::Error::other)?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn variable<'a>(info: &'a ModelInfo, name: &str) -> Option<&'a Variable> {
        info.variables.iter().find(|v| v.name == name)
    }

    #[test]
    fn connections_join_outputs_to_inputs_of_the_named_fmus() {
        let infos = components();
        let find = |id: &str| infos.iter().find(|i| i.identifier == id).unwrap();
        for (start, start_connector, end, end_connector) in CONNECTIONS {
            let out = variable(find(start), start_connector).unwrap();
            let input = variable(find(end), end_connector).unwrap();
            assert_eq!(out.causality, Causality::Output, "{start}.{start_connector}");
            assert_eq!(input.causality, Causality::Input, "{end}.{end_connector}");
        }
        let inputs: Vec<_> = CONNECTIONS.iter().map(|c| (c.2, c.3)).collect();
        for info in &infos {
            for v in info.variables.iter().filter(|v| v.causality == Causality::Input) {
                assert!(
                    inputs.contains(&(info.identifier, v.name)),
                    "{}.{} is fed",
                    info.identifier,
                    v.name
                );
            }
        }
    }

    #[test]
    fn each_set_holds_every_parameter_of_every_component_once() {
        let values = parameter_values(&scenario_of("table1"));
        for info in components() {
            for v in info
                .variables
                .iter()
                .filter(|v| v.causality == Causality::Parameter)
            {
                assert_eq!(
                    values.iter().filter(|p| p.name == v.name).count(),
                    1,
                    "{}",
                    v.name
                );
            }
        }
    }

    #[test]
    fn sets_take_the_presets_values_an_infinite_limit_as_zero() {
        let table1 = parameter_set("table1");
        assert!(table1.contains(r#"name="table1""#));
        assert!(table1.contains("<ssv:Parameter name=\"law.epsilon\">\n      <ssv:Real value=\"0.001\"/>"));
        assert!(table1.contains("<ssv:Parameter name=\"robot.v_max\">\n      <ssv:Real value=\"0.0\"/>"));
        assert!(
            table1.contains("<ssv:Parameter name=\"filter.enabled\">\n      <ssv:Boolean value=\"false\"/>")
        );
        let burger = parameter_set("table2-burger");
        assert!(burger.contains(r#"name="table2_burger""#));
        assert!(burger.contains("<ssv:Parameter name=\"law.c\">\n      <ssv:Real value=\"55.0\"/>"));
        assert!(burger.contains("control.quantisation = \"error-feedback\""));
        assert!(burger.contains("<ssv:Integer value=\"2\"/>"));
        assert!(
            !burger.contains("ssv:Enumeration"),
            "libcosim aborts on ssv:Enumeration"
        );
    }

    #[test]
    fn each_ssd_binds_each_component_to_its_own_file_of_one_set() {
        let files = descriptions();
        let file = |name: &str| &files.iter().find(|(n, _)| n == name).unwrap().1;
        for (ssd, set) in [
            ("SystemStructure.ssd", "table1"),
            ("table2.ssd", "table2"),
            ("table2_burger.ssd", "table2_burger"),
        ] {
            let text = file(ssd);
            assert_eq!(text.matches("<ssd:ParameterBinding ").count(), COMPONENTS.len());
            for id in COMPONENTS {
                let source = format!(r#"source="resources/{set}/{id}.ssv""#);
                assert_eq!(text.matches(&source).count(), 1, "{ssd}: {source}");
                assert!(file(&format!("resources/{set}/{id}.ssv")).contains(&format!(r#"name="{set}""#)));
            }
        }
    }

    #[test]
    fn a_components_set_holds_its_own_parameters_enumerations_by_their_alias() {
        for info in components() {
            let set = component_parameter_set("table2-burger", &info);
            let names: Vec<&str> = set
                .lines()
                .filter_map(|l| l.trim().strip_prefix(r#"<ssv:Parameter name=""#))
                .map(|l| l.trim_end_matches("\">"))
                .collect();
            let own: Vec<&str> = info
                .variables
                .iter()
                .filter(|v| v.causality == Causality::Parameter)
                .filter(|v| !matches!(v.kind, Kind::Enumeration(_)))
                .map(|v| v.name)
                .collect();
            assert_eq!(names, own, "{}", info.identifier);
            assert!(!set.contains("ssv:Enumeration"));
        }
        let controller = &components()[0];
        let set = component_parameter_set("table2-burger", controller);
        assert!(set.contains(
            "<ssv:Parameter name=\"control.quantisation_item\">\n      <!-- control.quantisation = \"error-feedback\" -->\n      <ssv:Integer value=\"2\"/>"
        ));
        assert!(set.contains("<ssv:Parameter name=\"law.c\">\n      <ssv:Real value=\"55.0\"/>"));
    }

    /// An importer that applies no set runs the components' start values: they must be the
    /// default set's. The standalone EscController starts at Table 2, so the package holds a
    /// copy of another identity.
    #[test]
    fn every_components_start_values_are_the_default_sets() {
        let table1 = scenario_of(PARAMETER_SETS[0]);
        let identifiers: Vec<&str> = components().iter().map(|info| info.identifier).collect();
        assert_eq!(identifiers, COMPONENTS);
        for info in components() {
            for p in component_parameters(&info, &table1) {
                // An item alias starts at 0, leaving its enumeration (of the same item) in charge.
                let name = p.alias_of.map_or(p.name, |(key, _)| key);
                let v = variable(&info, name).unwrap();
                assert_eq!(v.start, Some(p.value), "{}: {name}", info.identifier);
            }
        }
        let standalone = crate::models::esc_controller::info();
        let packaged = crate::models::esc_controller::loop_info();
        assert_ne!(standalone.guid(), packaged.guid());
        let law_c = |info: &ModelInfo| variable(info, "law.c").unwrap().start;
        assert_ne!(
            law_c(&standalone),
            law_c(&packaged),
            "Table 2's c is not Table 1's"
        );
        assert!(crate::models::instantiable()
            .iter()
            .any(|m| m.guid() == packaged.guid()));
    }

    #[test]
    fn the_packaged_controller_is_the_built_one_with_the_loops_description() {
        let dir = std::env::temp_dir().join(format!("esc-ssp-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let standalone = crate::models::esc_controller::info();
        let built =
            crate::package::package(&standalone, crate::cosimulation::Version::Fmi2, b"library", &dir)
                .unwrap();
        let packaged = packaged_component(&dir, &crate::models::esc_controller::loop_info()).unwrap();
        let mut archive = zip::ZipArchive::new(io::Cursor::new(packaged)).unwrap();
        let mut original = zip::ZipArchive::new(std::fs::File::open(&built).unwrap()).unwrap();
        assert_eq!(archive.len(), original.len());
        let loop_guid = crate::models::esc_controller::loop_info().guid();
        for name in DESCRIBING {
            let mut text = String::new();
            io::Read::read_to_string(&mut archive.by_name(name).unwrap(), &mut text).unwrap();
            assert!(text.contains(&loop_guid), "{name}");
        }
        for i in 0..original.len() {
            let name = original.by_index(i).unwrap().name().to_string();
            if !DESCRIBING.contains(&name.as_str()) {
                let (mut a, mut b) = (Vec::new(), Vec::new());
                io::Read::read_to_end(&mut original.by_index(i).unwrap(), &mut a).unwrap();
                io::Read::read_to_end(&mut archive.by_name(&name).unwrap(), &mut b).unwrap();
                assert_eq!(a, b, "{name}");
            }
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_step_is_a_fiftieth_of_the_dither_period_or_a_fifth_of_the_control_period() {
        assert_eq!(communication_step(&scenario_of("table1")), 2e-5);
        assert_eq!(communication_step(&scenario_of("table2")), 0.002);
        assert_eq!(communication_step(&scenario_of("table2-burger")), 0.001);
        let ssd = system_structure("table1");
        assert!(
            ssd.contains(r#"<osp:FixedStepAlgorithm baseStepSize="2e-5"/>"#),
            "{ssd}"
        );
        assert!(ssd.contains(r#"<ssd:DefaultExperiment startTime="0.0" stopTime="100.0">"#));
    }

    #[test]
    fn each_sets_step_keeps_the_composed_loop_passing_esc_check() {
        for name in PARAMETER_SETS {
            let s = scenario_of(name);
            let step = communication_step(&s);
            assert!(
                step <= esc_core::tuning::largest_master_step(&s),
                "{name}: {step}"
            );
        }
    }

    #[test]
    fn the_ssd_declares_the_ssp_namespaces_and_version() {
        let ssd = system_structure("table1");
        for ns in [SSD, SSC, SSV] {
            assert!(ssd.contains(ns), "{ns}");
        }
        assert!(ssd.contains(r#"version="1.0""#));
    }
}
