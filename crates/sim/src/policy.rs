//! A trained policy run natively: the MLP that `python -m aeolus.train` exports to
//! safetensors (format `aeolus-mlp-v1`), with its observation normalisation.

use std::path::Path;

use safetensors::SafeTensors;
use safetensors::tensor::Dtype;

use crate::task::LAYOUT_VERSION;

/// One linear layer: y = W·x + b, W row-major (outputs × inputs).
#[derive(Clone, Debug, PartialEq)]
struct Linear {
    weight: Vec<f32>,
    bias: Vec<f32>,
    inputs: usize,
    outputs: usize,
}

/// An exported actor: linear layers with SiLU between them, the normalisation
/// (obs − mean)/√(var + 1e-8) clipped to ±obs_clip in front, and the mean action clipped to
/// [−1, 1] behind (the deterministic action of the Gaussian policy).
#[derive(Clone, Debug, PartialEq)]
pub struct Policy {
    layers: Vec<Linear>,
    obs_mean: Vec<f32>,
    obs_var: Vec<f32>,
    obs_clip: f32,
    /// The observation layout version it was trained on.
    pub layout_version: u32,
}

fn tensor(st: &SafeTensors<'_>, name: &str, path: &str) -> Result<(Vec<f32>, Vec<usize>), String> {
    let t = st
        .tensor(name)
        .map_err(|e| format!("policy `{path}`: tensor `{name}`: {e}"))?;
    if t.dtype() != Dtype::F32 {
        return Err(format!(
            "policy `{path}`: tensor `{name}` is {:?}; expected F32",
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

impl Policy {
    /// Reads an `aeolus-mlp-v1` safetensors file; errors name the file and what is wrong
    /// (a missing tensor, a shape that does not chain, another layout version).
    pub fn load(path: &Path) -> Result<Self, String> {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| format!("policy `{name}`: {e}"))?;
        Self::from_bytes(&bytes, &name)
    }

    /// [`Policy::load`] from the file's bytes; `name` is used in errors.
    pub fn from_bytes(bytes: &[u8], name: &str) -> Result<Self, String> {
        let (_, meta) = SafeTensors::read_metadata(bytes)
            .map_err(|e| format!("policy `{name}`: not a safetensors file: {e}"))?;
        let st = SafeTensors::deserialize(bytes)
            .map_err(|e| format!("policy `{name}`: not a safetensors file: {e}"))?;
        let meta = meta.metadata().clone().unwrap_or_default();
        let get = |k: &str| {
            meta.get(k)
                .cloned()
                .ok_or_else(|| format!("policy `{name}`: metadata `{k}` is missing"))
        };
        let format = get("format")?;
        if format != "aeolus-mlp-v1" {
            return Err(format!(
                "policy `{name}`: format `{format}`; expected `aeolus-mlp-v1`"
            ));
        }
        if get("activation")? != "silu" {
            return Err(format!(
                "policy `{name}`: only the `silu` activation is supported"
            ));
        }
        let layout_version: u32 = get("layout_version")?
            .parse()
            .map_err(|e| format!("policy `{name}`: layout_version: {e}"))?;
        if layout_version != LAYOUT_VERSION {
            return Err(format!(
                "policy `{name}`: trained on observation layout {layout_version}; this build observes layout {LAYOUT_VERSION}"
            ));
        }
        let obs_clip: f32 = get("obs_clip")?
            .parse()
            .map_err(|e| format!("policy `{name}`: obs_clip: {e}"))?;
        let count: usize = get("layers")?
            .parse()
            .map_err(|e| format!("policy `{name}`: layers: {e}"))?;
        let mut layers: Vec<Linear> = Vec::with_capacity(count);
        for k in 0..count {
            let (weight, ws) = tensor(&st, &format!("layer.{k}.weight"), name)?;
            let (bias, bs) = tensor(&st, &format!("layer.{k}.bias"), name)?;
            if ws.len() != 2 || bs != [ws[0]] {
                return Err(format!(
                    "policy `{name}`: layer {k}: weight {ws:?} and bias {bs:?} do not match"
                ));
            }
            if let Some(prev) = layers.last() {
                if prev.outputs != ws[1] {
                    return Err(format!(
                        "policy `{name}`: layer {k} takes {} inputs; layer {} gives {}",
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
        let first = layers
            .first()
            .ok_or_else(|| format!("policy `{name}`: no layers"))?;
        let (obs_mean, ms) = tensor(&st, "obs_mean", name)?;
        let (obs_var, vs) = tensor(&st, "obs_var", name)?;
        if ms != [first.inputs] || vs != [first.inputs] {
            return Err(format!(
                "policy `{name}`: normalisation of {ms:?}/{vs:?} for {} inputs",
                first.inputs
            ));
        }
        if layers.last().map(|l| l.outputs) != Some(2) {
            return Err(format!(
                "policy `{name}`: the last layer must give 2 actions"
            ));
        }
        Ok(Self {
            layers,
            obs_mean,
            obs_var,
            obs_clip,
            layout_version,
        })
    }

    /// Length of the observation it takes.
    pub fn observation_length(&self) -> usize {
        self.layers[0].inputs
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
        [
            f64::from(x[0].clamp(-1.0, 1.0)),
            f64::from(x[1].clamp(-1.0, 1.0)),
        ]
    }
}
