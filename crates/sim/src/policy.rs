//! A trained policy run natively: the MLP that `python -m aeolus.train` exports to
//! safetensors (format `aeolus-mlp-v1`), with its observation normalisation.

use std::path::Path;

use aeolus_sensors::{RadarSpec, SonarSpec};
use safetensors::SafeTensors;
use safetensors::tensor::Dtype;

use crate::task::{ActionSpec, LAYOUT_VERSION, ObservationLayout, ObservationSpec};
use crate::training::TrainingSpec;

include!(concat!(env!("OUT_DIR"), "/builtin_policies.rs"));

/// The prefix that names a shipped policy (`builtin:colav`) where a policy file is asked for.
pub const BUILTIN_PREFIX: &str = "builtin:";

/// The names of the shipped policies (`assets/policies/NAME.safetensors`, embedded when
/// the crate is built).
pub fn builtin_policies() -> Vec<&'static str> {
    BUILTIN_POLICIES.iter().map(|(name, _)| *name).collect()
}

/// The bytes of the shipped policy `name`.
pub fn builtin_policy(name: &str) -> Option<&'static [u8]> {
    BUILTIN_POLICIES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, bytes)| *bytes)
}

/// The sensors a policy observes through and how often it decides: those of the training
/// scene it was trained in (its file's `scene` metadata), so that it runs in any scenario
/// whatever that scenario's own sensors; the defaults below for a file without it. Read
/// from the scene's JSON leniently: its other keys are ignored (a policy trained by a
/// later version, whose scene has keys this one does not know, still runs), and a missing
/// one is the training scene's default.
#[derive(Clone, Debug, PartialEq, serde::Deserialize)]
#[serde(default)]
pub struct PolicySensors {
    /// The sonar. Default: the training scene's default (a ping every 0.1 s).
    pub sonar: SonarSpec,
    /// The radar.
    pub radar: RadarSpec,
    /// The observation.
    pub observation: ObservationSpec,
    /// Physics steps per decision. Default 5.
    pub decision_period: usize,
    /// What its actions command: thrust and yaw (the paper's, and every file without the
    /// key), or thrust and a course offset for a heading loop.
    pub action: ActionSpec,
}

impl Default for PolicySensors {
    fn default() -> Self {
        Self::of(&TrainingSpec::default())
    }
}

impl PolicySensors {
    /// The sensors of a training scene.
    pub fn of(spec: &TrainingSpec) -> Self {
        Self {
            sonar: spec.sonar,
            radar: spec.radar,
            observation: spec.observation,
            decision_period: spec.decision_period,
            action: spec.action,
        }
    }

    /// The observation layout they give.
    pub fn layout(&self) -> ObservationLayout {
        ObservationLayout::new(self.sonar.rays, &self.observation)
    }
}

/// The controller a residual policy's actions are added to: its file's `base` metadata
/// (JSON, `{"kind": "sbmpc", "stand_on_range": 190.0, "land_distance": 40.0}`), absent for
/// a policy that steers
/// alone. With a base, the network observes the base's action (thrust, yaw) appended to
/// the observation ([`BASE_OBSERVATIONS`] more inputs) and the vessel is steered by their
/// sum, clipped to [−1, 1]: residual policy learning (Silver et al. 2018, Johannink et al.
/// 2019), where a network learns the correction to a controller rather than the whole
/// behaviour. Why here: the SB-MPC baseline keeps the rules between vessels (and, since it
/// has the chart, off the land), and a network learned from a fresh start kept clear by
/// turning the wrong way
/// (issue 17); a correction on top starts from the baseline's behaviour and is trained on
/// what the baseline lacks.
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum PolicyBase {
    /// The SB-MPC baseline on the policy's own radar, deciding at each of its decisions
    /// ([`crate::world::sbmpc_helm::SbmpcHelm`]) at the cruise speed (the scenario's
    /// `speed`, else the policy's `[action] cruise_speed`, else its own speed), the
    /// baseline's default parameters otherwise.
    Sbmpc {
        /// Holds course and speed for a vessel it stands on for until that vessel is this
        /// close, m ([`aeolus_colav::sbmpc::SbmpcParams::stand_on_range`]). None: acts for
        /// every target.
        #[serde(default)]
        stand_on_range: Option<f64>,
        /// Keeps this far off the land of the world's chart, m
        /// ([`aeolus_colav::sbmpc::SbmpcParams::land_distance`]). Default 0, the land not
        /// weighed: the base of the files written before SB-MPC had a chart
        /// (`builtin:colav_residual`).
        #[serde(default)]
        land_distance: f64,
    },
}

/// The inputs a base adds to a residual policy's observation: its thrust and yaw.
pub const BASE_OBSERVATIONS: usize = 2;

/// The observation `sensors` give, and a `base`'s action behind it.
fn observation_length(sensors: &PolicySensors, base: Option<&PolicyBase>) -> usize {
    sensors.layout().len + base.map_or(0, |_| BASE_OBSERVATIONS)
}

impl PolicyBase {
    /// The SB-MPC parameters of an `sbmpc` base.
    pub fn sbmpc_params(&self) -> aeolus_colav::sbmpc::SbmpcParams {
        match *self {
            PolicyBase::Sbmpc {
                stand_on_range,
                land_distance,
            } => aeolus_colav::sbmpc::SbmpcParams {
                stand_on_range,
                land_distance,
                ..Default::default()
            },
        }
    }
}

/// What is wrong with a policy file.
#[derive(Debug, thiserror::Error)]
pub enum PolicyError {
    /// The file could not be read.
    #[error("policy `{path}`: {source}")]
    Read {
        /// The file.
        path: String,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not an `aeolus-mlp-v1` policy, or not one this vessel can run.
    #[error("policy `{path}`: {reason}")]
    Invalid {
        /// The file (or the name given to [`Policy::from_bytes`]).
        path: String,
        /// What is wrong: a missing tensor, a shape that does not chain, another layout.
        reason: String,
    },
}

/// A [`PolicyError::Invalid`] for `path`, its reason formatted.
macro_rules! bad {
    ($path:expr, $($reason:tt)+) => {
        PolicyError::Invalid {
            path: $path.to_string(),
            reason: format!($($reason)+),
        }
    };
}

/// One linear layer: y = W·x + b, W row-major (outputs × inputs).
#[derive(Clone, Debug, PartialEq)]
struct Linear {
    weight: Vec<f32>,
    bias: Vec<f32>,
    inputs: usize,
    outputs: usize,
}

/// How the network's output becomes the Gaussian's mean: the file's `squash` metadata.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Squash {
    /// The output is the mean (`clip`, and every file without the key): the controller
    /// clips it to [−1, 1].
    #[default]
    Clip,
    /// The mean is tanh of the output (`tanh`), inside the action bounds.
    Tanh,
}

/// An exported actor: linear layers with SiLU between them, the normalisation
/// (obs − mean)/√(var + 1e-8) clipped to ±obs_clip in front, and behind, the mean action
/// (the output, or its tanh: [`Squash`]) clipped to [−1, 1] (the deterministic action of
/// the Gaussian policy).
#[derive(Clone, Debug, PartialEq)]
pub struct Policy {
    layers: Vec<Linear>,
    obs_mean: Vec<f32>,
    obs_var: Vec<f32>,
    obs_clip: f32,
    /// How the last layer's output becomes the mean action.
    pub squash: Squash,
    /// The observation layout version it was trained on.
    pub layout_version: u32,
    /// The sensors and decision period it was trained with.
    pub sensors: PolicySensors,
    /// The training scene's configuration (JSON), when the file records it.
    pub scene: Option<String>,
    /// The trainer's hyperparameters (JSON), when the file records them.
    pub ppo: Option<String>,
    /// The controller its actions are added to, for a residual policy.
    pub base: Option<PolicyBase>,
    /// The file it was loaded from (or the name given to [`Policy::from_bytes`]).
    pub name: String,
}

fn tensor(
    st: &SafeTensors<'_>,
    name: &str,
    path: &str,
) -> Result<(Vec<f32>, Vec<usize>), PolicyError> {
    let t = st
        .tensor(name)
        .map_err(|e| bad!(path, "tensor `{name}`: {e}"))?;
    if t.dtype() != Dtype::F32 {
        return Err(bad!(
            path,
            "tensor `{name}` is {:?}; expected F32",
            t.dtype()
        ));
    }
    let values = t
        .data()
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    Ok((values, t.shape().to_vec()))
}

/// The `count` linear layers of a policy file, checked to chain.
fn read_layers(st: &SafeTensors<'_>, count: usize, name: &str) -> Result<Vec<Linear>, PolicyError> {
    let mut layers: Vec<Linear> = Vec::with_capacity(count);
    for k in 0..count {
        let (weight, ws) = tensor(st, &format!("layer.{k}.weight"), name)?;
        let (bias, bs) = tensor(st, &format!("layer.{k}.bias"), name)?;
        if ws.len() != 2 || bs != [ws[0]] {
            return Err(bad!(
                name,
                "layer {k}: weight {ws:?} and bias {bs:?} do not match"
            ));
        }
        if let Some(prev) = layers.last() {
            if prev.outputs != ws[1] {
                return Err(bad!(
                    name,
                    "layer {k} takes {} inputs; layer {} gives {}",
                    ws[1],
                    k - 1,
                    prev.outputs
                ));
            }
        }
        layers.push(Linear {
            weight,
            bias,
            inputs: ws[1],
            outputs: ws[0],
        });
    }
    Ok(layers)
}

impl Policy {
    /// The policy `source` names: a shipped one (`builtin:NAME`) or a file, relative to
    /// `base` unless absolute.
    pub fn open(source: &str, base: &Path) -> Result<Self, PolicyError> {
        if let Some(name) = source.strip_prefix(BUILTIN_PREFIX) {
            let bytes = builtin_policy(name).ok_or_else(|| {
                bad!(
                    source,
                    "no such built-in policy: allowed {:?}",
                    builtin_policies()
                        .iter()
                        .map(|n| format!("{BUILTIN_PREFIX}{n}"))
                        .collect::<Vec<_>>()
                )
            })?;
            return Self::from_bytes(bytes, source);
        }
        let path = Path::new(source);
        if path.is_absolute() {
            Self::load(path)
        } else {
            Self::load(&base.join(path))
        }
    }

    /// Reads an `aeolus-mlp-v1` safetensors file; errors name the file and what is wrong
    /// (a missing tensor, a shape that does not chain, another layout version).
    pub fn load(path: &Path) -> Result<Self, PolicyError> {
        let name = path.display().to_string();
        // A policy of a few wide layers is megabytes; 1 GiB bounds a mistaken input.
        let bytes =
            aeolus_hull::load::read_limited(path, 1 << 30).map_err(|source| PolicyError::Read {
                path: name.clone(),
                source,
            })?;
        Self::from_bytes(&bytes, &name)
    }

    /// [`Policy::load`] from the file's bytes; `name` is used in errors.
    pub fn from_bytes(bytes: &[u8], name: &str) -> Result<Self, PolicyError> {
        let (_, meta) = SafeTensors::read_metadata(bytes)
            .map_err(|e| bad!(name, "not a safetensors file: {e}"))?;
        let st = SafeTensors::deserialize(bytes)
            .map_err(|e| bad!(name, "not a safetensors file: {e}"))?;
        let meta = meta.metadata().clone().unwrap_or_default();
        let get = |k: &str| {
            meta.get(k)
                .cloned()
                .ok_or_else(|| bad!(name, "metadata `{k}` is missing"))
        };
        let format = get("format")?;
        if format != "aeolus-mlp-v1" {
            return Err(bad!(name, "format `{format}`; expected `aeolus-mlp-v1`"));
        }
        if get("activation")? != "silu" {
            return Err(bad!(name, "only the `silu` activation is supported"));
        }
        let layout_version: u32 = get("layout_version")?
            .parse()
            .map_err(|e| bad!(name, "layout_version: {e}"))?;
        if layout_version != LAYOUT_VERSION {
            return Err(bad!(
                name,
                "trained on observation layout {layout_version}; this build observes layout {LAYOUT_VERSION}"
            ));
        }
        let obs_clip: f32 = get("obs_clip")?
            .parse()
            .map_err(|e| bad!(name, "obs_clip: {e}"))?;
        let squash = match meta.get("squash").map(String::as_str) {
            None | Some("clip") => Squash::Clip,
            Some("tanh") => Squash::Tanh,
            Some(other) => {
                return Err(bad!(
                    name,
                    "metadata `squash` = `{other}`: allowed `clip` or `tanh`"
                ));
            }
        };
        let count: usize = get("layers")?
            .parse()
            .map_err(|e| bad!(name, "layers: {e}"))?;
        let layers = read_layers(&st, count, name)?;
        let first = layers.first().ok_or_else(|| bad!(name, "no layers"))?;
        let (obs_mean, ms) = tensor(&st, "obs_mean", name)?;
        let (obs_var, vs) = tensor(&st, "obs_var", name)?;
        if ms != [first.inputs] || vs != [first.inputs] {
            return Err(bad!(
                name,
                "normalisation of {ms:?}/{vs:?} for {} inputs",
                first.inputs
            ));
        }
        if layers.last().map(|l| l.outputs) != Some(2) {
            return Err(bad!(name, "the last layer must give 2 actions"));
        }
        let scene = meta.get("scene").cloned();
        let sensors = match &scene {
            Some(json) => serde_json::from_str::<PolicySensors>(json)
                .map_err(|e| bad!(name, "metadata `scene`: {e}"))?,
            None => PolicySensors::default(),
        };
        let base = match meta.get("base") {
            Some(json) => {
                let base = serde_json::from_str::<PolicyBase>(json)
                    .map_err(|e| bad!(name, "metadata `base`: {e}"))?;
                base.sbmpc_params()
                    .validate()
                    .map_err(|e| bad!(name, "metadata `base`: {e}"))?;
                if sensors.action.steering != crate::task::Steering::Yaw {
                    return Err(bad!(
                        name,
                        "metadata `base` needs a policy steering by yaw (its scene's `[action] steering`)"
                    ));
                }
                Some(base)
            }
            None => None,
        };
        // A file without the scene is checked where it is put to use
        // ([`crate::world::PolicyPilot::check`]): it may be a network of its own.
        let len = observation_length(&sensors, base.as_ref());
        if scene.is_some() && len != first.inputs {
            return Err(bad!(
                name,
                "it takes {} observations; the sensors it was trained with give {len}",
                first.inputs
            ));
        }
        Ok(Self {
            layers,
            obs_mean,
            obs_var,
            obs_clip,
            squash,
            layout_version,
            sensors,
            scene,
            ppo: meta.get("ppo").cloned(),
            base,
            name: name.to_owned(),
        })
    }

    /// Length of the observation it takes.
    pub fn observation_length(&self) -> usize {
        self.layers[0].inputs
    }

    /// Length of the observation its sensors and base give: the sensors' layout, and the
    /// base's action behind it ([`BASE_OBSERVATIONS`]) for a residual policy.
    pub fn expected_observation_length(&self) -> usize {
        observation_length(&self.sensors, self.base.as_ref())
    }

    /// The action [thrust, yaw] ∈ [−1, 1]² for `obs` (of [`Policy::observation_length`]).
    pub fn act(&self, obs: &[f32]) -> [f64; 2] {
        let mut x: Vec<f32> = obs
            .iter()
            .zip(self.obs_mean.iter().zip(&self.obs_var))
            .map(|(&o, (&m, &v))| {
                ((o - m) / (v + 1e-8).sqrt()).clamp(-self.obs_clip, self.obs_clip)
            })
            .collect();
        let last = self.layers.len() - 1;
        for (k, layer) in self.layers.iter().enumerate() {
            let mut y = layer.bias.clone();
            for (o, yo) in y.iter_mut().enumerate() {
                let row = &layer.weight[o * layer.inputs..(o + 1) * layer.inputs];
                *yo += row.iter().zip(&x).map(|(w, v)| w * v).sum::<f32>();
            }
            if k < last {
                for v in &mut y {
                    *v /= 1.0 + (-*v).exp(); // SiLU: v·σ(v)
                }
            }
            x = y;
        }
        if self.squash == Squash::Tanh {
            for v in &mut x {
                *v = v.tanh();
            }
        }
        [
            f64::from(x[0].clamp(-1.0, 1.0)),
            f64::from(x[1].clamp(-1.0, 1.0)),
        ]
    }
}
