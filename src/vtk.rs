//! VTK output of the wall, the tracers and the velocity field, for ParaView
//! (legacy `.vtk` files written with the `vtkio` crate). Compiled only with the
//! cargo feature `vtk` (off by default: vtkio 0.6 pulls in nom 3, which every
//! build warns "will be rejected by a future version of Rust"). Only written when
//! asked: `cargo run --release --features vtk --example vtk_export -- SCENE STATE.json DIR`
//! turns a `tubepump run --save-state` file into `DIR/wall.vtk`,
//! `DIR/velocity.vtk` and (with tracers) `DIR/tracers.vtk`.

use std::path::Path;

use vtkio::model::{
    Attribute, Attributes, ByteOrder, DataArray, DataSet, ElementType, Extent, IOBuffer, ImageDataPiece, Piece, PolyDataPiece,
    Version, VertexNumbers, Vtk,
};

use crate::{Error, Scene, State};

fn io_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Io(format!("{}: {e}", path.display()))
}

fn export(vtk: Vtk, path: &Path) -> Result<(), Error> {
    vtk.export_be(path).map_err(|e| io_err(path, e))
}

/// The tube wall as polygons: point (k1, k2) is `k1 * m1 + k2` (state.md's
/// order), quad (k1, k2)-(k1+1, k2)-(k1+1, k2+1)-(k1, k2+1), hoop index
/// periodic; point data `displacement` = R - distance to the axis (positive
/// inward) when `axis_radius` is given. A circle (m2 = 1) is one closed polygon.
pub fn wall(points: &[[f64; 3]], m1: usize, m2: usize, axis_radius: Option<([f64; 2], f64)>) -> Vtk {
    let mut polys = Vec::new();
    let mut n = 0u32;
    if m2 <= 1 {
        polys.push(m1 as u32);
        polys.extend((0..m1 as u32).collect::<Vec<_>>());
        n = 1;
    } else {
        for k1 in 0..m2 - 1 {
            for k2 in 0..m1 {
                let a = (k1 * m1 + k2) as u32;
                let b = ((k1 + 1) * m1 + k2) as u32;
                let c = ((k1 + 1) * m1 + (k2 + 1) % m1) as u32;
                let d = (k1 * m1 + (k2 + 1) % m1) as u32;
                polys.extend([4, a, b, c, d]);
                n += 1;
            }
        }
    }
    let mut point = Vec::new();
    if let Some((axis, r)) = axis_radius {
        let disp: Vec<f64> = points.iter().map(|p| r - ((p[0] - axis[0]).powi(2) + (p[1] - axis[1]).powi(2)).sqrt()).collect();
        point.push(Attribute::DataArray(DataArray::scalars("displacement", 1).with_data(disp)));
    }
    poly_vtk(
        "tubepump wall",
        points,
        PolyDataPiece {
            points: IOBuffer::F64(points.iter().flatten().copied().collect()),
            polys: Some(VertexNumbers::Legacy { num_cells: n, vertices: polys }),
            data: Attributes { point, cell: vec![] },
            ..Default::default()
        },
    )
}

/// Points as vertices (the tracers).
pub fn cloud(points: &[[f64; 3]]) -> Vtk {
    let mut verts = Vec::with_capacity(2 * points.len());
    for i in 0..points.len() as u32 {
        verts.extend([1, i]);
    }
    poly_vtk(
        "tubepump tracers",
        points,
        PolyDataPiece {
            points: IOBuffer::F64(points.iter().flatten().copied().collect()),
            verts: Some(VertexNumbers::Legacy { num_cells: points.len() as u32, vertices: verts }),
            ..Default::default()
        },
    )
}

fn poly_vtk(title: &str, _points: &[[f64; 3]], piece: PolyDataPiece) -> Vtk {
    Vtk {
        version: Version::new((4, 2)),
        title: title.into(),
        byte_order: ByteOrder::BigEndian,
        file_path: None,
        data: DataSet::PolyData { meta: None, pieces: vec![Piece::Inline(Box::new(piece))] },
    }
}

/// The velocity on the nodes as structured points (ImageData) with the vector
/// `u`: `u[c]` in the core's order (i * ny + j) * nz + k, reordered to VTK's
/// (x fastest); node (i, j, k) at (i h, j h, k h).
pub fn velocity(nx: usize, ny: usize, nz: usize, h: f64, u: [&[f64]; 3]) -> Vtk {
    let mut v = Vec::with_capacity(3 * nx * ny * nz);
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let idx = (i * ny + j) * nz + k;
                v.extend([u[0][idx], u[1][idx], u[2][idx]]);
            }
        }
    }
    let extent = Extent::Dims([nx as u32, ny as u32, nz as u32]);
    Vtk {
        version: Version::new((4, 2)),
        title: "tubepump velocity".into(),
        byte_order: ByteOrder::BigEndian,
        file_path: None,
        data: DataSet::ImageData {
            extent: extent.clone(),
            origin: [0.0; 3],
            spacing: [h as f32; 3],
            meta: None,
            pieces: vec![Piece::Inline(Box::new(ImageDataPiece {
                extent,
                data: Attributes {
                    point: vec![Attribute::DataArray(DataArray {
                        name: "u".into(),
                        elem: ElementType::Vectors,
                        data: IOBuffer::F64(v),
                    })],
                    cell: vec![],
                },
            }))],
        },
    }
}

/// Writes `dir/wall.vtk`, `dir/velocity.vtk` and, when the state has tracers,
/// `dir/tracers.vtk` for a state of `scene` (binary legacy VTK, which ParaView opens).
pub fn write_state(dir: &Path, scene: &Scene, state: &State) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
    let (m1, m2, axis) = match scene.tube() {
        Some(t) => (t.m1, t.m2, Some(([scene.lx / 2.0, scene.ly / 2.0], t.radius))),
        None => (state.points.len(), 1, None),
    };
    // the tube's points come first (a baffle's follow them)
    export(wall(&state.points[..(m1 * m2).min(state.points.len())], m1, m2, axis), &dir.join("wall.vtk"))?;
    let h = scene.spacing();
    let u = [&state.u[0][..], &state.u[1][..], &state.u[2][..]];
    export(velocity(state.nx, state.ny, state.nz, h, u), &dir.join("velocity.vtk"))?;
    if !state.tracers.is_empty() {
        export(cloud(&state.tracers), &dir.join("tracers.vtk"))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn polys(v: &Vtk) -> (u32, Vec<u32>, Vec<Attribute>) {
        let DataSet::PolyData { pieces, .. } = &v.data else { panic!("not poly data") };
        let Piece::Inline(p) = &pieces[0] else { panic!("not inline") };
        let Some(VertexNumbers::Legacy { num_cells, vertices }) = &p.polys else { panic!("no polygons") };
        (*num_cells, vertices.clone(), p.data.point.clone())
    }

    #[test]
    fn wall_is_one_quad_per_cell_periodic_in_the_hoop_with_the_inward_displacement() {
        // 2 rings of 3 points at radius 0.9 around the axis (0, 0) of a tube of radius 1
        let pts: Vec<[f64; 3]> = (0..2)
            .flat_map(|k1| {
                (0..3).map(move |k2| {
                    let t = k2 as f64 * 2.0 * std::f64::consts::PI / 3.0;
                    [0.9 * t.cos(), 0.9 * t.sin(), k1 as f64]
                })
            })
            .collect();
        let (n, v, point) = polys(&wall(&pts, 3, 2, Some(([0.0, 0.0], 1.0))));
        assert_eq!(n, 3);
        assert_eq!(v, [4, 0, 3, 4, 1, 4, 1, 4, 5, 2, 4, 2, 5, 3, 0]);
        let Attribute::DataArray(DataArray { name, data: IOBuffer::F64(d), .. }) = &point[0] else { panic!("no displacement") };
        assert_eq!(name, "displacement");
        assert!(d.len() == 6 && d.iter().all(|x| (x - 0.1).abs() < 1e-12), "{d:?}");
        // a circle (m2 = 1) is one closed polygon
        let (n, v, _) = polys(&wall(&pts[..3], 3, 1, None));
        assert_eq!((n, v), (1, vec![3, 0, 1, 2]));
    }

    #[test]
    fn velocity_is_reordered_x_fastest() {
        let (nx, ny, nz) = (2, 3, 4);
        let u: [Vec<f64>; 3] = std::array::from_fn(|c| (0..nx * ny * nz).map(|n| (10 * n + c) as f64).collect());
        let v = velocity(nx, ny, nz, 0.5, [&u[0], &u[1], &u[2]]);
        let DataSet::ImageData { pieces, spacing, .. } = &v.data else { panic!("not image data") };
        assert_eq!(*spacing, [0.5; 3]);
        let Piece::Inline(p) = &pieces[0] else { panic!("not inline") };
        let Attribute::DataArray(DataArray { data: IOBuffer::F64(d), .. }) = &p.data.point[0] else { panic!("no u") };
        // VTK's node m = i + nx (j + ny k) holds the core's (i ny + j) nz + k
        for (i, j, k) in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 2, 3), (0, 2, 1)] {
            let (m, n) = (i + nx * (j + ny * k), (i * ny + j) * nz + k);
            assert_eq!(&d[3 * m..3 * m + 3], &[u[0][n], u[1][n], u[2][n]], "node {i},{j},{k}");
        }
    }

    #[test]
    fn a_state_is_written_as_files_that_read_back() {
        let scene = Scene::builtin("fast").unwrap();
        let state = crate::Simulation::new(Scene { threads: 1, ..scene.clone() }).unwrap().save_state();
        let dir = std::env::temp_dir().join(format!("tubepump-vtk-test-{}", std::process::id()));
        write_state(&dir, &scene, &state).unwrap();
        let back = Vtk::import(dir.join("wall.vtk")).unwrap();
        let (n, _, _) = polys(&back);
        let t = scene.tube().unwrap();
        assert_eq!(n as usize, (t.m2 - 1) * t.m1);
        assert!(dir.join("velocity.vtk").metadata().unwrap().len() as usize > 3 * 8 * state.nx * state.ny * state.nz);
        assert!(!dir.join("tracers.vtk").exists(), "no tracers, no tracers.vtk");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
