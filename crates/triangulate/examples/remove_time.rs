//! Times removing and re-inserting vertices of a large 3D mesh (development aid).
use finer_triangulate::DelaunayMesh3;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut s = 12345u64;
    let mut next = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let pts: Vec<[f64; 3]> = (0..200_000).map(|_| [next(), next(), next()]).collect();
    let mut mesh = DelaunayMesh3::new(&pts)?;
    let t = std::time::Instant::now();
    let n = 2_000;
    for v in 0..n {
        mesh.remove(v * 97)?;
    }
    let removing = t.elapsed().as_secs_f64();
    let t = std::time::Instant::now();
    for v in 0..n {
        mesh.insert(pts[(v * 97) as usize])?;
    }
    println!(
        "remove {:.1} us, insert {:.1} us per vertex",
        1e6 * removing / n as f64,
        1e6 * t.elapsed().as_secs_f64() / n as f64
    );
    Ok(())
}
