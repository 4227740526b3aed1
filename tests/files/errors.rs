//! Bad files give errors that name the file, the line and the key, and change nothing.

use frf::io::config::read_fluid_params;
use frf::io::scene::Scene;
use frf::FluidParams;

fn fluid_error(text: &str) -> String {
    let dir = crate::scratch(&format!("fluid{}", text.len()));
    let p = crate::write(&dir, "fluido.obj.info", text);
    read_fluid_params(&p, &FluidParams::default())
        .unwrap_err()
        .to_string()
}

#[test]
fn fluid_info_errors_name_file_line_and_key() {
    let e = fluid_error("adhesion = 0.9\n\nmax_repulsoin = 3\n");
    assert!(e.contains("fluido.obj.info:3"), "{e}");
    assert!(
        e.contains("max_repulsoin") && e.contains("did you mean `max_repulsion`"),
        "{e}"
    );

    let e = fluid_error("# lava\nadhesion = 1.2\n");
    assert!(
        e.contains(":2") && e.contains("`adhesion`") && e.contains("[0, 1]"),
        "{e}"
    );

    let e = fluid_error("sample_count = many\n");
    assert!(
        e.contains(":1") && e.contains("sample_count") && e.contains("whole number"),
        "{e}"
    );

    let e = fluid_error("damping = sometimes\n");
    assert!(e.contains("exact, power_of_dt, per_frame"), "{e}");

    let e = fluid_error("adhesion 0.9\n");
    assert!(e.contains(":1") && e.contains("parameter=value"), "{e}");
}

#[test]
fn scene_errors_name_file_line_and_key() {
    let dir = crate::scratch("scene");
    let p = crate::write(&dir, "bad.scene", "terrain = incline\nterrain.angel = 30\n");
    let e = Scene::from_scene_file(&p).unwrap_err().to_string();
    assert!(
        e.contains("bad.scene:2") && e.contains("did you mean `terrain.angle`"),
        "{e}"
    );

    let p = crate::write(
        &dir,
        "bad2.scene",
        "terrain = incline\nterrain.angle = 95\n",
    );
    let e = Scene::from_scene_file(&p).unwrap_err().to_string();
    assert!(
        e.contains("bad2.scene:2") && e.contains("terrain.angle"),
        "{e}"
    );

    let p = crate::write(&dir, "bad3.scene", "fluid = nowhere.obj\n");
    let e = Scene::from_scene_file(&p).unwrap_err().to_string();
    assert!(
        e.contains("bad3.scene:1") && e.contains("nowhere.obj"),
        "{e}"
    );

    let p = crate::write(&dir, "bad4.scene", "fluid.adhesion = -1\n");
    let e = Scene::from_scene_file(&p).unwrap_err().to_string();
    assert!(e.contains("bad4.scene:1") && e.contains("adhesion"), "{e}");

    let p = crate::write(&dir, "bad5.scene", "blob.position = 1, 2\n");
    let e = Scene::from_scene_file(&p).unwrap_err().to_string();
    assert!(e.contains("bad5.scene:1") && e.contains("x, y, z"), "{e}");
}

#[test]
fn a_mesh_that_is_not_a_cap_is_refused_naming_its_vertices() {
    let dir = crate::scratch("notcap");
    // A tetrahedron: its top vertex projects inside, but the bottom face folds under.
    let obj = "v 0 0 0\nv 1 0 0\nv 0 0 1\nv 0.2 1 0.2\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";
    let p = crate::write(&dir, "tetra.obj", obj);
    let e = frf::RestShape::from_obj(&p).unwrap_err().to_string();
    assert!(e.contains("tetra.obj") && e.contains("not a cap"), "{e}");

    // A vertex straight above another.
    let obj = "v 0 0 0\nv 1 0 0\nv 0 0 1\nv 0 1 0\nf 1 2 4\nf 2 3 4\n";
    let p = crate::write(&dir, "stacked.obj", obj);
    let e = frf::RestShape::from_obj(&p).unwrap_err().to_string();
    // tobj renumbers vertices in the order the faces use them; the error also says where they
    // stand in the file.
    assert!(
        e.contains("OBJ vertex 1 on line 1") && e.contains("OBJ vertex 4 on line 4"),
        "{e}"
    );
}

#[test]
fn config_txt_errors_name_file_and_line() {
    let dir = crate::scratch("config");
    let data = crate::root().join("Data");
    let text = format!(
        "fluid = {}\nterrain = {}\nwindow_widht = 800\n",
        data.join("fluido.obj").display(),
        data.join("terreno.obj").display()
    );
    let p = crate::write(&dir, "config.txt", &text);
    let e = Scene::from_config(&p).unwrap_err().to_string();
    assert!(
        e.contains("config.txt:3") && e.contains("did you mean `window_width`"),
        "{e}"
    );

    let p = crate::write(&dir, "config2.txt", "terrain = flat.obj\n");
    let e = Scene::from_config(&p).unwrap_err().to_string();
    assert!(
        e.contains("config2.txt") && e.contains("`fluid` is not set"),
        "{e}"
    );
}

/// The coarse-SC keys: `cap.control_points` in a scene file and `control_mesh` in a scene file
/// or `Data/config.txt` give a blob with fewer control points than SV vertices; a control mesh
/// for a cap, a cap too small for its rings, and a control mesh whose footprint does not
/// cover the fluid's are errors naming the file and line (and, for the mesh, the file and the
/// OBJ vertex).
#[test]
fn coarse_sc_keys_drive_a_finer_sv_and_bad_ones_are_named() {
    let dir = crate::scratch("coarse");
    let p = crate::write(&dir, "a.scene", "fluid = cap\ncap.control_points = 61\n");
    let s = Scene::from_scene_file(&p).unwrap();
    assert_eq!((s.rest.len(), s.rest.surface_len()), (61, 201));
    let b = s.blob().unwrap();
    assert_eq!((b.len(), b.surface_vertices().len()), (61, 201));

    let to_v = |m: &frf::generate::GeneratedMesh| -> Vec<frf::Vector> {
        m.positions
            .iter()
            .map(|p| frf::Vector::new(p[0], p[1], p[2]))
            .collect()
    };
    let c = frf::generate::cap_mesh(1.0, 0.5, 4, 61);
    let coarse = dir.join("coarse.obj");
    frf::io::obj::write_obj(&coarse, "c", &to_v(&c), None, &c.triangles).unwrap();
    let fluido = crate::root().join("Data/fluido.obj");
    let text = format!(
        "fluid = {}\ncontrol_mesh = {}\n",
        fluido.display(),
        coarse.display()
    );
    let s = Scene::from_scene_file(&crate::write(&dir, "b.scene", &text)).unwrap();
    assert_eq!((s.rest.len(), s.rest.surface_len()), (61, 201));
    let text = format!(
        "fluid = {}\nterrain = {}\ncontrol_mesh = {}\n",
        fluido.display(),
        crate::root().join("Data/terreno.obj").display(),
        coarse.display()
    );
    let s = Scene::from_config(&crate::write(&dir, "config.txt", &text)).unwrap();
    assert_eq!((s.rest.len(), s.rest.surface_len()), (61, 201));

    let text = format!("fluid = cap\ncontrol_mesh = {}\n", coarse.display());
    let e = Scene::from_scene_file(&crate::write(&dir, "c.scene", &text))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("c.scene:2") && e.contains("cap.control_points"),
        "{e}"
    );

    let p = crate::write(
        &dir,
        "d.scene",
        "cap.control_points = 5\ncap.control_rings = 3\n",
    );
    let e = Scene::from_scene_file(&p).unwrap_err().to_string();
    assert!(e.contains("d.scene:1") && e.contains("3 rings"), "{e}");

    let w = frf::generate::cap_mesh(2.0, 0.5, 4, 61);
    let wide = dir.join("wide.obj");
    frf::io::obj::write_obj(&wide, "w", &to_v(&w), None, &w.triangles).unwrap();
    let text = format!(
        "fluid = {}\ncontrol_mesh = {}\n",
        fluido.display(),
        wide.display()
    );
    let e = Scene::from_scene_file(&crate::write(&dir, "e.scene", &text))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("e.scene:2")
            && e.contains("wide.obj")
            && e.contains("mismatched footprints: control mesh vertex")
            && e.contains("OBJ vertex"),
        "{e}"
    );
}
