//! VTK output of the wall, the tracers and the velocity field, for ParaView
//! (legacy `.vtk` files written with the `vtkio` crate). Only written when
//! asked: `cargo run --release --example vtk_export -- SCENE STATE.json DIR`
//! turns a `tubepump run --save-state` file into `DIR/wall.vtk`,
//! `DIR/velocity.vtk` and (with tracers) `DIR/tracers.vtk`.

use std::path::Path;

use vtkio::model::{
    Attribute, Attributes, ByteOrder, DataArray, DataSet, ElementType, Extent, ImageDataPiece, IOBuffer, Piece,
    PolyDataPiece, Version, VertexNumbers, Vtk,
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
        let disp: Vec<f64> =
            points.iter().map(|p| r - ((p[0] - axis[0]).powi(2) + (p[1] - axis[1]).powi(2)).sqrt()).collect();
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
