"""glTF export (groovers.export_gltf, groovers export-gltf): the files are read back with two
readers other than the writer's own code — pygltflib's loader for the raw document (accessors,
material slots, samplers) and trimesh's glTF importer, with the glTF 2.0 JSON schema that
trimesh ships — and the textures decoded with Pillow."""

from __future__ import annotations

import io
import json
import os
import pathlib
import subprocess
import sys
from typing import Any

import numpy as np
import pygltflib
import pytest
import trimesh
from PIL import Image
from trimesh.exchange.gltf import validate

import groovers
from groovers import gltf as G
from groovers.gltf import roughness_of
from groovers.cli import main

#: The plane: twice as wide as deep, so that swapping u and v, or sx and sy, shows.
SIZE = (2.0, 1.0)
STONE = groovers.Material((0.6, 0.55, 0.5))  # no specular colour: roughness 1
BRASS = groovers.Material((0.55, 0.42, 0.18), (0.6, 0.5, 0.3), 40)
#: A groove of brass along v = 0.25 over the left half of the plane only (u 0.3 to 0.9).
GROOVE_V, GROOVE_HALF_WIDTH = 0.25, 0.08


def _scene(**paths_material: Any) -> groovers.Scene:
    return groovers.Scene(
        camera=groovers.Camera(eye=(1.0, -1.0, 1.0), target=(1.0, 0.5, 0.0)),
        surface=groovers.Surface(
            "stone", {"stone": STONE, "brass": BRASS},
            {"v": groovers.Profile([(-GROOVE_HALF_WIDTH, 0), (0, -0.05), (GROOVE_HALF_WIDTH, 0)])},
            [groovers.Path([(0.3, GROOVE_V), (0.9, GROOVE_V)], "v", material="brass", cap="butt")],
        ),
        mesh=groovers.Plane(SIZE),
    )


@pytest.fixture(scope="module")
def exported(tmp_path_factory: pytest.TempPathFactory) -> tuple[pathlib.Path, groovers.Maps]:
    path = tmp_path_factory.mktemp("gltf") / "plate.glb"
    maps = groovers.export_gltf(_scene(), path, 64, ao_samples=8)
    return path, maps


def _accessor(doc: pygltflib.GLTF2, index: int) -> np.ndarray:
    """An accessor's data, decoded from the GLB's binary chunk by the glTF rules."""
    acc = doc.accessors[index]
    view = doc.bufferViews[acc.bufferView]
    width = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}[acc.type]
    dtype = {5126: "<f4", 5123: "<u2", 5125: "<u4"}[acc.componentType]
    start = (view.byteOffset or 0) + (acc.byteOffset or 0)
    data = np.frombuffer(doc.binary_blob(), dtype, acc.count * width, start)
    return data.reshape(acc.count, width) if width > 1 else data


def _png(doc: pygltflib.GLTF2, texture: int) -> np.ndarray:
    """The pixels of a texture's embedded PNG, decoded by Pillow, as (H, W, 4) uint8."""
    image = doc.images[doc.textures[texture].source]
    assert image.mimeType == "image/png"
    view = doc.bufferViews[image.bufferView]
    data = doc.binary_blob()[view.byteOffset:view.byteOffset + view.byteLength]
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return np.asarray(Image.open(io.BytesIO(data)).convert("RGBA"))


def _srgb8(rgb: tuple[float, float, float]) -> list[int]:
    """Linear RGB as 8-bit sRGB (IEC 61966-2-1), written out here rather than taken from the
    exporter."""
    return [round((12.92 * c if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055) * 255)
            for c in rgb]


def _texel(uv: np.ndarray, shape: tuple[int, int]) -> tuple[int, int]:
    """(row, column) of the texel that nearest sampling at glTF UV (s, t) reads: the image's
    first row is t = 0 (glTF's UV origin is the top-left corner)."""
    rows, cols = shape
    return min(int(uv[1] * rows), rows - 1), min(int(uv[0] * cols), cols - 1)


def _uv_at(doc: pygltflib.GLTF2, point: np.ndarray) -> np.ndarray:
    """The exported TEXCOORD_0 at a point of the quad, interpolated from the exported vertices
    (positions and UVs are affine on the quad: a least-squares fit is exact)."""
    attrs = doc.meshes[0].primitives[0].attributes
    position = _accessor(doc, attrs.POSITION).astype(np.float64)
    uv = _accessor(doc, attrs.TEXCOORD_0).astype(np.float64)
    design = np.column_stack([position[:, [0, 2]], np.ones(len(position))])
    coef, *_ = np.linalg.lstsq(design, uv, rcond=None)
    return np.array([point[0], point[2], 1.0]) @ coef


# -------------------------------------------------------------------------------------------
# the mesh
# -------------------------------------------------------------------------------------------


def test_the_quad_has_y_up_positions_normals_tangents_and_flipped_uvs(
    exported: tuple[pathlib.Path, groovers.Maps],
) -> None:
    path, _ = exported
    doc = pygltflib.GLTF2().load(str(path))
    assert doc.asset.version == "2.0" and doc.asset.generator.startswith("groovers ")
    (mesh,) = doc.meshes
    (prim,) = mesh.primitives
    assert prim.mode == pygltflib.TRIANGLES
    attrs = prim.attributes
    position = _accessor(doc, attrs.POSITION)
    normal = _accessor(doc, attrs.NORMAL)
    tangent = _accessor(doc, attrs.TANGENT)
    uv = _accessor(doc, attrs.TEXCOORD_0)
    indices = _accessor(doc, prim.indices)
    assert doc.accessors[attrs.TANGENT].type == "VEC4"
    sx, sy = SIZE
    # Texture (u, v, h) -> glTF (u, h, -v): the plane lies in y = 0 over x in [0, sx],
    # z in [-sy, 0].
    corners = {(0.0, 0.0), (sx, 0.0), (sx, sy), (0.0, sy)}
    assert {(float(x), float(-z)) for x, _, z in position} == corners
    assert np.all(position[:, 1] == 0)
    acc = doc.accessors[attrs.POSITION]
    assert acc.min == [0.0, 0.0, -sy] and acc.max == [sx, 0.0, 0.0]
    np.testing.assert_array_equal(normal, np.tile([0, 1, 0], (4, 1)))
    # TANGENT: unit, orthogonal to the normal, along +u (+X), w = ±1.
    np.testing.assert_allclose(np.linalg.norm(tangent[:, :3], axis=1), 1.0)
    np.testing.assert_allclose(np.einsum("ij,ij->i", tangent[:, :3], normal), 0.0)
    assert set(np.abs(tangent[:, 3]).tolist()) == {1.0}
    # TEXCOORD_0 = (u / sx, 1 - v / sy): the top-left corner of the image is (0, sy).
    np.testing.assert_allclose(uv[:, 0], position[:, 0] / sx)
    np.testing.assert_allclose(uv[:, 1], 1.0 + position[:, 2] / sy)
    # Two triangles that face up (+Y), covering the quad.
    assert sorted(indices.tolist()) == [0, 0, 1, 2, 2, 3]
    for a, b, c in indices.reshape(-1, 3):
        face = np.cross(position[b] - position[a], position[c] - position[a])
        assert face[1] > 0 and face[0] == face[2] == 0


def test_the_tangent_frame_matches_the_uvs(exported: tuple[pathlib.Path, groovers.Maps]) -> None:
    """glTF: the tangent points along +s, the bitangent cross(N, T) * w along -t (the image's up,
    where the normal map's green points)."""
    doc = pygltflib.GLTF2().load(str(exported[0]))
    attrs = doc.meshes[0].primitives[0].attributes
    position = _accessor(doc, attrs.POSITION).astype(np.float64)
    uv = _accessor(doc, attrs.TEXCOORD_0).astype(np.float64)
    normal = _accessor(doc, attrs.NORMAL).astype(np.float64)
    tangent = _accessor(doc, attrs.TANGENT).astype(np.float64)
    # d(position)/d(s, t) from the vertices: position = p0 + s * dp_ds + t * dp_dt.
    design = np.column_stack([uv, np.ones(4)])
    coef, *_ = np.linalg.lstsq(design, position, rcond=None)
    dp_ds, dp_dt = coef[0], coef[1]
    bitangent = np.cross(normal[0], tangent[0, :3]) * tangent[0, 3]
    np.testing.assert_allclose(tangent[0, :3], dp_ds / np.linalg.norm(dp_ds), atol=1e-12)
    np.testing.assert_allclose(bitangent, -dp_dt / np.linalg.norm(dp_dt), atol=1e-12)


def test_trimesh_reads_the_same_mesh_and_a_valid_document(
    exported: tuple[pathlib.Path, groovers.Maps],
) -> None:
    path, maps = exported
    scene = trimesh.load(str(path), force="scene")
    (mesh,) = scene.geometry.values()
    sx, sy = SIZE
    assert sorted(map(tuple, mesh.vertices.tolist())) == sorted(
        [(0.0, 0.0, 0.0), (sx, 0.0, 0.0), (sx, 0.0, -sy), (0.0, 0.0, -sy)])
    # trimesh turns glTF's UVs back to OpenGL's (origin bottom-left): that is (u / sx, v / sy).
    np.testing.assert_allclose(mesh.visual.uv, np.column_stack(
        [mesh.vertices[:, 0] / sx, -mesh.vertices[:, 2] / sy]))
    np.testing.assert_allclose(mesh.face_normals, np.tile([0, 1, 0], (2, 1)))
    assert mesh.area == pytest.approx(sx * sy)
    material = mesh.visual.material
    assert isinstance(material, trimesh.visual.material.PBRMaterial)
    assert material.metallicFactor == 0.0 and material.roughnessFactor == 1.0
    rows, cols = maps.shape
    for image in (material.baseColorTexture, material.normalTexture, material.occlusionTexture,
                  material.metallicRoughnessTexture):
        assert image is not None and image.size == (cols, rows)
    # The JSON chunk is a valid glTF 2.0 document (the schema, through jsonschema), and the
    # check does catch a broken one.
    header = json.loads(pygltflib.GLTF2().load(str(path)).gltf_to_json())
    validate(header)
    del header["asset"]
    with pytest.raises(Exception, match="asset"):
        validate(header)


# -------------------------------------------------------------------------------------------
# the material and its textures
# -------------------------------------------------------------------------------------------


def test_the_material_slots_and_texel_values(exported: tuple[pathlib.Path, groovers.Maps]) -> None:
    path, maps = exported
    doc = pygltflib.GLTF2().load(str(path))
    (material,) = doc.materials
    pbr = material.pbrMetallicRoughness
    assert pbr.metallicFactor == 0.0 and pbr.roughnessFactor == 1.0
    assert pbr.baseColorFactor == [1.0, 1.0, 1.0, 1.0]
    assert material.alphaMode == "OPAQUE"
    assert material.occlusionTexture.index == pbr.metallicRoughnessTexture.index
    slots = {pbr.baseColorTexture.index, material.normalTexture.index,
             material.occlusionTexture.index}
    assert len(slots) == 3 and len(doc.textures) == len(doc.images) == 3
    (sampler,) = doc.samplers
    assert (sampler.wrapS, sampler.wrapT) == (33071, 33071)  # clamp: the plane ends there
    rows, cols = maps.shape
    assert (rows, cols) == (32, 64)

    base = _png(doc, pbr.baseColorTexture.index)
    normal = _png(doc, material.normalTexture.index)
    orm = _png(doc, material.occlusionTexture.index)
    for texels in (base, normal, orm):
        assert texels.shape == (rows, cols, 4)
        assert np.all(texels[..., 3] == 255)
    # Base colour (an sRGB slot in glTF): each texel's material diffuse, sRGB-encoded.
    index = {name: k for k, (name, _) in enumerate(maps.materials)}
    brass, stone = maps.material == index["brass"], maps.material == index["stone"]
    assert brass.sum() > 20 and stone.sum() > 1000
    assert np.all(base[brass][:, :3] == _srgb8(BRASS.diffuse))
    assert np.all(base[stone][:, :3] == _srgb8(STONE.diffuse))
    assert _srgb8(STONE.diffuse) == [203, 196, 188]  # encoded: linear would be 153, 140, 128
    # Normal (linear): the OpenGL-convention normals, (n + 1) / 2 in 8 bits.
    expected = np.clip(np.rint((maps.normal_in("opengl") + 1) / 2 * 255), 0, 255)
    np.testing.assert_array_equal(normal[..., :3], expected)
    assert normal[..., 1].max() > 140 and normal[..., 1].min() < 115  # both walls seen
    # Occlusion in red, roughness in green (per material), metallic 0 in blue.
    assert maps.ao is not None and maps.ao.min() < 0.9
    np.testing.assert_array_equal(orm[..., 0], np.rint(maps.ao * 255))
    assert np.all(orm[brass][:, 1] == round(roughness_of(BRASS) * 255))
    assert np.all(orm[stone][:, 1] == 255)
    assert np.all(orm[..., 2] == 0)
    extras = material.extras["groovers"]
    assert extras["plane_size"] == list(SIZE) and extras["texture_size"] == [cols, rows]
    assert [p["name"] for p in extras["palette"]] == ["stone", "brass"]


def test_a_feature_at_a_known_uv_lands_on_its_texel(
    exported: tuple[pathlib.Path, groovers.Maps],
) -> None:
    """Sample the exported base-colour texture at the exported UVs of points given in glTF
    coordinates (X = u, Z = -v): the brass groove is at v = 0.25 on the left half only, so a flip
    of v or a swap of u and v would put stone there."""
    doc = pygltflib.GLTF2().load(str(exported[0]))
    material = doc.materials[0]
    base = _png(doc, material.pbrMetallicRoughness.baseColorTexture.index)
    shape = base.shape[:2]

    def colour_at(u: float, v: float) -> list[int]:
        row, col = _texel(_uv_at(doc, np.array([u, 0.0, -v])), shape)
        return base[row, col, :3].tolist()

    assert colour_at(0.6, GROOVE_V) == _srgb8(BRASS.diffuse)
    assert colour_at(0.6, 1.0 - GROOVE_V) == _srgb8(STONE.diffuse)  # mirrored in v
    assert colour_at(2.0 - 0.6, GROOVE_V) == _srgb8(STONE.diffuse)  # mirrored in u
    assert colour_at(GROOVE_V, 0.6) == _srgb8(STONE.diffuse)  # u and v swapped


def test_the_normal_map_through_the_tangent_frame_gives_the_surface_normal(
    exported: tuple[pathlib.Path, groovers.Maps],
) -> None:
    """A viewer's shading normal — T * x + B * y + N * z with B = cross(N, T) * w, from the
    exported normal texture at the exported UVs — is the baked normal turned into glTF's axes:
    on the groove's wall below its centre line (smaller v) it tilts towards +v, glTF's -Z."""
    path, maps = exported
    doc = pygltflib.GLTF2().load(str(path))
    attrs = doc.meshes[0].primitives[0].attributes
    n_axis = _accessor(doc, attrs.NORMAL)[0].astype(np.float64)
    tangent = _accessor(doc, attrs.TANGENT)[0].astype(np.float64)
    bitangent = np.cross(n_axis, tangent[:3]) * tangent[3]
    texels = _png(doc, doc.materials[0].normalTexture.index)
    sx, sy = SIZE
    u, v = 0.6, GROOVE_V - GROOVE_HALF_WIDTH / 2  # on the lower wall
    row, col = _texel(_uv_at(doc, np.array([u, 0.0, -v])), texels.shape[:2])
    x, y, z = texels[row, col, :3] / 255 * 2 - 1
    shading = tangent[:3] * x + bitangent * y + n_axis * z
    shading /= np.linalg.norm(shading)
    # The baked normal at the texel that covers (u, v) in the maps' own convention.
    rows, cols = maps.shape
    j, i = int((sy - v) / sy * rows), int(u / sx * cols)
    nu, nv, nh = maps.normal[j, i]
    assert nv > 0.3  # a wall facing +v
    np.testing.assert_allclose(shading, [nu, nh, -nv], atol=0.02)


def test_roughness_comes_from_shininess() -> None:
    assert roughness_of(STONE) == 1.0
    assert roughness_of(BRASS) == pytest.approx((2 / 42) ** 0.25)
    assert roughness_of(groovers.Material((1, 1, 1), (1, 1, 1), 0)) == 1.0
    smoother = roughness_of(groovers.Material((1, 1, 1), (1, 1, 1), 400))
    assert 0 < smoother < roughness_of(BRASS)


def test_without_occlusion_there_is_no_occlusion_texture(tmp_path: pathlib.Path) -> None:
    path = tmp_path / "flat.glb"
    maps = groovers.export_gltf(_scene(), path, 16, ao_samples=0)
    assert maps.ao is None
    doc = pygltflib.GLTF2().load(str(path))
    material = doc.materials[0]
    assert material.occlusionTexture is None
    orm = _png(doc, material.pbrMetallicRoughness.metallicRoughnessTexture.index)
    assert np.all(orm[..., 0] == 255)


def test_a_gltf_file_is_self_contained_and_the_same_document(
    tmp_path: pathlib.Path, exported: tuple[pathlib.Path, groovers.Maps],
) -> None:
    path = tmp_path / "plate.gltf"
    groovers.export_gltf(_scene(), path, 64, ao_samples=8)
    text = path.read_text(encoding="utf-8")
    header = json.loads(text)
    (buffer,) = header["buffers"]
    assert buffer["uri"].startswith("data:application/octet-stream;base64,")
    assert os.listdir(tmp_path) == ["plate.gltf"]  # no .bin or .png beside it
    validate(header)
    glb = pygltflib.GLTF2().load(str(exported[0]))
    gltf = pygltflib.GLTF2().load(str(path))
    assert gltf.get_data_from_buffer_uri(gltf.buffers[0].uri) == glb.binary_blob()
    loaded = trimesh.load(str(path), force="scene")
    (mesh,) = loaded.geometry.values()
    assert mesh.visual.material.baseColorTexture.size == (64, 32)


def test_document_from_maps_already_baked(tmp_path: pathlib.Path) -> None:
    scene = _scene()
    maps = groovers.bake_maps(scene, (8, 4))
    document = G.gltf_document(scene, maps, name="plate")
    G.write_gltf(document, tmp_path / "plate.glb")
    doc = pygltflib.GLTF2().load(str(tmp_path / "plate.glb"))
    assert doc.nodes[0].name == doc.meshes[0].name == doc.materials[0].name == "plate"
    assert _png(doc, 0).shape == (4, 8, 4)


# -------------------------------------------------------------------------------------------
# errors and writing
# -------------------------------------------------------------------------------------------


def test_bad_arguments_are_named(tmp_path: pathlib.Path) -> None:
    scene = _scene()
    with pytest.raises(ValueError, match=r"^path: expected a \.glb or \.gltf"):
        groovers.export_gltf(scene, tmp_path / "plate.obj")
    with pytest.raises(ValueError, match="^ao_samples must be between 0"):
        groovers.export_gltf(scene, tmp_path / "plate.glb", 8, ao_samples=-1)
    with pytest.raises(ValueError, match="^resolution must be between 1"):
        groovers.export_gltf(scene, tmp_path / "plate.glb", 0)
    with pytest.raises(ValueError, match="^name: expected a non-empty string"):
        groovers.export_gltf(scene, tmp_path / "plate.glb", 8, name="")
    with pytest.raises(TypeError, match="^maps: expected groovers.Maps"):
        G.gltf_document(scene, "maps")  # type: ignore[arg-type]
    other = groovers.Maps(np.zeros((2, 2), np.float32), np.tile(np.float32([0, 0, 1]), (2, 2, 1)),
                          np.zeros((2, 2), np.int32), (0.0, 0.0), materials=[("gold", (1, 1, 0))])
    with pytest.raises(ValueError, match="^maps.materials: 'gold' is not a material of the scene"):
        G.gltf_document(scene, other)
    with pytest.raises(FileNotFoundError):
        groovers.export_gltf(scene, tmp_path / "missing" / "plate.glb", 8, ao_samples=0)
    assert os.listdir(tmp_path) == []


def _write_scene(folder: pathlib.Path) -> pathlib.Path:
    path = folder / "plate.json"
    _scene().to_json(path)
    return path


def test_cli_writes_the_asset_and_reports_it(tmp_path: pathlib.Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    scene = _write_scene(tmp_path)
    out = tmp_path / "plate.glb"
    assert main(["export-gltf", str(scene), "-o", str(out), "--resolution", "32",
                 "--ao-samples", "4"]) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    lines = captured.out.splitlines()
    assert lines[0].startswith(f"baked 32x16 maps of {scene}") and "4 rays a texel" in lines[0]
    assert lines[1] == (f"wrote {out} (binary glTF 2.0: the 2 x 1 plane, 32x16 textures: base "
                        "colour, normal, occlusion/roughness/metallic)")
    doc = pygltflib.GLTF2().load(str(out))
    assert doc.nodes[0].name == "plate"  # the scene file's name
    assert main(["export-gltf", str(scene), "-o", str(tmp_path / "p.gltf"), "--resolution", "8",
                 "--ao-samples", "0", "--name", "tile", "-q"]) == 0
    assert capsys.readouterr() == ("", "")
    assert pygltflib.GLTF2().load(str(tmp_path / "p.gltf")).materials[0].name == "tile"


def test_cli_as_a_process_prints_nothing_on_stderr(tmp_path: pathlib.Path) -> None:
    scene = _write_scene(tmp_path)
    env = {k: v for k, v in os.environ.items() if k != "XDG_RUNTIME_DIR"}
    result = subprocess.run(
        [sys.executable, "-m", "groovers", "export-gltf", str(scene), "-o", "plate.glb",
         "--resolution", "16", "--ao-samples", "2"],
        capture_output=True, text=True, timeout=300, cwd=tmp_path, env=env)
    assert result.returncode == 0 and result.stderr == "", result.stderr
    assert "wrote plate.glb" in result.stdout
    assert (tmp_path / "plate.glb").read_bytes()[:4] == b"glTF"


@pytest.mark.parametrize(("args", "message"), [
    (["-o", "plate.obj"], "argument -o/--output: 'plate.obj': write the asset to a .glb or .gltf"),
    (["-o", "p.glb", "--resolution", "0"], "argument --resolution: must be between 1 and"),
    (["-o", "p.glb", "--ao-samples", "-1"], "argument --ao-samples: must be between 0 and 4096"),
    (["-o", "p.glb", "--ao-samples", "many"], "argument --ao-samples: expected a whole number"),
    (["-o", "p.glb", "--ao-distance", "-1"], "argument --ao-distance: must be positive"),
    ([], "the following arguments are required: -o/--output"),
])
def test_cli_usage_errors_exit_2(tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str],
                                 args: list[str], message: str) -> None:
    scene = _write_scene(tmp_path)
    with pytest.raises(SystemExit) as exit_:
        main(["export-gltf", str(scene), *args])
    assert exit_.value.code == 2
    assert message in capsys.readouterr().err
    assert sorted(os.listdir(tmp_path)) == ["plate.json"]


def test_cli_checks_the_output_before_the_scene_and_writes_nothing_on_failure(
    tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch,
) -> None:
    scene = _write_scene(tmp_path)
    # A missing folder: refused before the (missing) scene is read.
    assert main(["export-gltf", str(tmp_path / "none.json"), "-o",
                 str(tmp_path / "missing" / "p.glb")]) == 2
    assert "no such folder" in capsys.readouterr().err
    (tmp_path / "folder.glb").mkdir()
    assert main(["export-gltf", str(scene), "-o", str(tmp_path / "folder.glb")]) == 2
    assert "it is a folder" in capsys.readouterr().err
    assert main(["export-gltf", str(scene), "-o", str(tmp_path / "p.glb"), "--name", " "]) == 2
    assert "--name: expected a non-empty name" in capsys.readouterr().err
    # An invalid scene: exit 2 naming the field.
    bad = tmp_path / "bad.json"
    d = json.loads(scene.read_text(encoding="utf-8"))
    d["surface"]["paths"][0]["profile"] = "w"
    bad.write_text(json.dumps(d), encoding="utf-8")
    assert main(["export-gltf", str(bad), "-o", str(tmp_path / "p.glb")]) == 2
    assert "surface.paths[0].profile" in capsys.readouterr().err
    # The write itself fails (after the bake): exit 1, the old file as it was, no temporary
    # file left.
    old = tmp_path / "old.glb"
    old.write_bytes(b"old")

    def disk_full(src: str, dst: str) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", disk_full)
    assert main(["export-gltf", str(scene), "-o", str(old), "--resolution", "8",
                 "--ao-samples", "0"]) == 1
    monkeypatch.undo()
    assert capsys.readouterr().err == f"groovers: error: cannot write {old}: No space left on device\n"
    assert old.read_bytes() == b"old"
    assert sorted(os.listdir(tmp_path)) == ["bad.json", "folder.glb", "old.glb", "plate.json"]


def test_help_names_the_command_and_the_exit_codes(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["--help"])
    assert "export-gltf" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        main(["export-gltf", "--help"])
    out = capsys.readouterr().out
    assert "exit status:" in out and ".gltf" in out and "--ao-samples" in out
