"""Scenes from trimesh objects (``Scene.from_trimesh``): reads their arrays and calls
``Scene.add_mesh`` / ``Scene.add_material``; trimesh itself is optional."""

import numpy as np


def _linear(srgb):
    """8-bit sRGB colours (trimesh's) as linear floats (Lambert's)."""
    c = np.asarray(srgb, dtype=np.float64)[..., :3] / 255.0
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def _image(material):
    """The material's colour texture as an 8-bit array (H × W × C), or None: a PBR material's
    base colour texture, a simple material's image (PIL images, as trimesh loads them)."""
    image = getattr(material, "baseColorTexture", None)
    if image is None:
        image = getattr(material, "image", None)
    if image is None:
        return None
    if getattr(image, "mode", None) not in (None, "L", "LA", "RGB", "RGBA"):
        image = image.convert("RGBA")  # palette and other modes
    array = np.asarray(image)
    return array if array.dtype == np.uint8 and array.ndim in (2, 3) else None


def _material(scene, visual, name, textured):
    """The material of a texture visual (its base or diffuse colour, linear, and its colour
    texture when the mesh has texture coordinates, ``textured``), or None."""
    material = getattr(visual, "material", None)
    if material is None:
        return None
    color = getattr(material, "baseColorFactor", None)
    if color is None:
        color = getattr(material, "main_color", None)
    keys = {}
    image = _image(material) if textured else None
    if image is not None:
        keys["diffuse_texture"] = image  # 8-bit sRGB colour, row 0 at the top (PIL's)
    if color is None and not keys:
        return None
    if color is not None:
        # Material colours are linear (glTF's baseColorFactor), which trimesh keeps as 8 bits.
        color = np.asarray(color)
        diffuse = color[:3] / 255.0 if color.dtype.kind in "iu" else color[:3].astype(np.float64)
        keys["diffuse"] = [float(v) for v in diffuse]
    unique, i = name, 1
    while unique in scene.material_names:
        unique, i = f"{name}.{i}", i + 1
    return scene.add_material(unique, **keys)


def from_trimesh(obj):
    """A :class:`lambert.Scene` of a ``trimesh.Trimesh`` or ``trimesh.Scene``: one object per
    mesh instance (scene-graph transforms kept), vertex normals, UVs, vertex colours (8-bit sRGB
    decoded to linear, as Lambert's PLY loader does), each material's base colour (linear)
    and its colour texture (a PBR material's base colour texture or a simple material's
    image, as an sRGB texture, when the mesh has texture coordinates); other texture maps
    are not converted, and non-triangle geometry (paths, point clouds) is skipped. No camera or light is added:
    call :meth:`Scene.frame` for the automatic ones."""
    try:
        import trimesh
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("Scene.from_trimesh needs trimesh (pip install trimesh)") from e
    from ._lambert import Scene

    if isinstance(obj, trimesh.Trimesh):
        items = [("mesh", obj, None)]
    elif isinstance(obj, trimesh.Scene):
        items = []
        for node in obj.graph.nodes_geometry:
            transform, geometry = obj.graph[node]
            mesh = obj.geometry[geometry]
            if isinstance(mesh, trimesh.Trimesh):
                items.append((str(node), mesh, transform))
    else:
        raise TypeError(f"Scene.from_trimesh: expected a trimesh.Trimesh or trimesh.Scene, got {type(obj).__name__}")
    scene = Scene()
    for name, mesh, transform in items:
        visual = mesh.visual
        colors = uvs = material = None
        if visual.kind == "vertex":
            colors = _linear(visual.vertex_colors)
        elif visual.kind == "texture":
            if getattr(visual, "uv", None) is not None and len(visual.uv) == len(mesh.vertices):
                uvs = visual.uv
            material = _material(scene, visual, name, uvs is not None)
        scene.add_mesh(mesh.vertices, mesh.faces, normals=mesh.vertex_normals, uvs=uvs, colors=colors,
                       material=material, transform=transform, name=name)
    return scene
