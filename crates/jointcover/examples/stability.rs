//! Compares region labels and portals of the bundled 2D scenes at h, h/2, h/4.
use std::collections::BTreeSet;
fn signature(c: &finer_jointcover::JointCover) -> (BTreeSet<String>, BTreeSet<(String, String)>) {
    let labels = c.regions.iter().map(|r| r.label.to_string()).collect();
    let portals = c
        .portals
        .iter()
        .map(|p| {
            (
                c.regions[p.regions[0].0 as usize].label.to_string(),
                c.regions[p.regions[1].0 as usize].label.to_string(),
            )
        })
        .collect();
    (labels, portals)
}
fn main() -> Result<(), Box<dyn std::error::Error>> {
    for (name, _) in finer_jointcover::bundled::SCENES {
        let Some(scene) = finer_jointcover::bundled::load(name) else {
            continue;
        };
        let scene = scene?;
        let h = finer_jointcover::default_resolution(&scene);
        let base = finer_jointcover::decompose(
            &scene,
            &finer_jointcover::DecomposeOptions {
                resolution: Some(h),
            },
        )?;
        let s0 = signature(&base);
        for f in if scene.dim() == 2 {
            vec![0.25, 0.5, 2.0, 4.0, 8.0]
        } else {
            vec![2.0]
        } {
            let c = finer_jointcover::decompose(
                &scene,
                &finer_jointcover::DecomposeOptions {
                    resolution: Some(h / f),
                },
            )?;
            let s = signature(&c);
            let dl: Vec<_> = s0.0.symmetric_difference(&s.0).collect();
            let dp: Vec<_> = s0.1.symmetric_difference(&s.1).collect();
            println!(
                "{name} h/{f}: regions {} vs {}, label diff {:?}, portal diff {:?}",
                base.regions.len(),
                c.regions.len(),
                dl,
                dp.len()
            );
        }
    }
    Ok(())
}
