"""Scenes from trimesh objects (``Scene.from_trimesh``): reads their arrays and calls
``Scene.add_mesh`` / ``Scene.add_material``; trimesh itself is optional."""

import numpy as np


def _linear(srgb):
    """8-bit sRGB colours (trimesh's) as linear floats (Lambert's)."""
    c = np.asarray(srgb, dtype=np.float64)[..., :3] / 255.0
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def _material(scene, visual, name):
    """The material of a texture visual (its base or diffuse colour, linear; textures are
    not converted), or None."""
    material = getattr(visual, "material", None)
    if material is None:
        return None
    color = getattr(material, "baseColorFactor", None)
    if color is None:
        color = getattr(material, "main_color", None)
    if color is None:
        return None
    # Material colours are linear (glTF's baseColorFactor), which trimesh keeps as 8 bits.
    color = np.asarray(color)
    diffuse = color[:3] / 255.0 if color.dtype.kind in "iu" else color[:3].astype(np.float64)
    unique, i = name, 1
    while unique in scene.material_names:
        unique, i = f"{name}.{i}", i + 1
    return scene.add_material(unique, diffuse=[float(v) for v in diffuse])


def from_trimesh(obj):
    """A :class:`lambert.Scene` of a ``trimesh.Trimesh`` or ``trimesh.Scene``: one object per
    mesh instance (scene-graph transforms kept), vertex normals, UVs, vertex colours (8-bit sRGB
    decoded to linear, as Lambert's PLY loader does) and each material's base colour (linear). Texture images are not converted, and
    non-triangle geometry (paths, point clouds) is skipped. No camera or light is added:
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
            material = _material(scene, visual, name)
        scene.add_mesh(mesh.vertices, mesh.faces, normals=mesh.vertex_normals, uvs=uvs, colors=colors,
                       material=material, transform=transform, name=name)
    return scene
