"""Offscreen OpenGL through pyrender: platform choice, one renderer per process, a fast shader.

Platform: ``PYOPENGL_PLATFORM`` must be set before OpenGL is first imported,
so ``offscreen()`` decides it here, never at package import: the user's
choice if set, else EGL (Mesa's llvmpipe works without a GPU or display),
else OSMesa.  Each is probed with ctypes before PyOpenGL loads; when neither
works, ``RenderUnavailable`` names the Debian packages to install.

pyrender 0.1.45 pitfalls handled here:

* it uses ``np.infty``, gone in numpy 2: aliased before import;
* ``import pyrender`` loads pyglet, which wants a display: ``PYGLET_HEADLESS=1``;
* ``renderer.delete()`` terminates the EGL display every live renderer
  shares, so a process keeps exactly one renderer and never deletes it;
* its shader cache keys programs by context id, which OSMesa changes on every
  draw (shaders recompiled each frame): our cache keys by name and defines only;
* its PBR shader is most of the frame time on llvmpipe, and every frame it
  also reads back and linearises the depth buffer: we install a small
  Blinn-Phong shader (with the capsule stretch, ``runtime.render.geometry``)
  and read colour only;
* it draws meshes far to near by node origin, the same for all our instanced
  meshes, so the order fell to set iteration and changed between processes:
  ``DRAW_ORDER`` fixes it (same pixels from any process);
* its framebuffer always has 4x multisampling: ``set_antialiasing`` chooses.

Instance matrices of dynamic layers are re-uploaded with ``glBufferSubData``
into the buffers pyrender made, instead of rebuilding meshes every frame.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import functools
import importlib.metadata
import os
import re
import sys
import types
from typing import Any

import numpy as np

from runtime.errors import RenderUnavailable

from .geometry import BACKGROUND, SHAPES, Layer, Shape

PACKAGES_HINT = (
    "install Debian's EGL and Mesa packages: apt-get install libegl1 libgl1 libgl1-mesa-dri "
    "(or, for OSMesa, libosmesa6 and PyOpenGL>=3.1.10), or set PYOPENGL_PLATFORM to a working platform"
)

_PLATFORM: str | None = None
_OFFSCREEN: Any = None


def _probe_egl() -> str | None:
    """None when an EGL display initialises the way pyrender opens it (first device), else why not."""
    name = ctypes.util.find_library("EGL") or "libEGL.so.1"
    try:
        lib = ctypes.CDLL(name)
    except OSError as e:
        return f"libEGL not found ({e})"
    vp, cint = ctypes.c_void_p, ctypes.c_int
    lib.eglGetProcAddress.restype = vp
    lib.eglGetProcAddress.argtypes = [ctypes.c_char_p]
    lib.eglGetDisplay.restype = vp
    lib.eglGetDisplay.argtypes = [vp]
    lib.eglInitialize.argtypes = [vp, ctypes.POINTER(cint), ctypes.POINTER(cint)]
    saved = os.environ.pop("DISPLAY", None)  # as pyrender does: an off-screen display, not X's
    try:
        dpy = None
        query = lib.eglGetProcAddress(b"eglQueryDevicesEXT")
        platform_display = lib.eglGetProcAddress(b"eglGetPlatformDisplayEXT")
        if query and platform_display:
            query_devices = ctypes.CFUNCTYPE(cint, cint, ctypes.POINTER(vp), ctypes.POINTER(cint))(query)
            get_display = ctypes.CFUNCTYPE(vp, cint, vp, vp)(platform_display)
            count = cint()
            if not query_devices(0, None, ctypes.byref(count)) or count.value < 1:
                return "no EGL device (libgl1-mesa-dri brings Mesa's llvmpipe)"
            devices = (vp * count.value)()
            query_devices(count.value, devices, ctypes.byref(count))
            dpy = get_display(0x313F, devices[0], None)  # EGL_PLATFORM_DEVICE_EXT
        else:
            dpy = lib.eglGetDisplay(None)
        if not dpy:
            return "no EGL display"
        major, minor = cint(), cint()
        if not lib.eglInitialize(dpy, ctypes.byref(major), ctypes.byref(minor)):
            return "eglInitialize failed"
    finally:
        if saved is not None:
            os.environ["DISPLAY"] = saved
    return None


def _probe_osmesa() -> str | None:
    name = ctypes.util.find_library("OSMesa")
    if name is None:
        return "libOSMesa not found"
    try:
        ctypes.CDLL(name)
    except OSError as e:
        return f"libOSMesa does not load ({e})"
    try:
        version = importlib.metadata.version("PyOpenGL")
    except importlib.metadata.PackageNotFoundError:
        return "PyOpenGL is not installed"
    parts = tuple(int(p) for p in version.split(".")[:3] if p.isdigit())
    if parts < (3, 1, 10):
        return f"OSMesa needs PyOpenGL>=3.1.10 (this is {version})"
    return None


def choose_platform() -> str:
    """Set ``PYOPENGL_PLATFORM`` (once, before OpenGL is imported) and return it."""
    global _PLATFORM
    if _PLATFORM is not None:
        return _PLATFORM
    chosen = os.environ.get("PYOPENGL_PLATFORM")
    if chosen is None and "OpenGL" in sys.modules:
        raise RenderUnavailable(
            "OpenGL was imported before the renderer could choose a platform",
            hint="set PYOPENGL_PLATFORM=egl before starting, or import runtime.render before OpenGL",
        )
    if chosen is None:
        reasons = []
        for name, probe in (("egl", _probe_egl), ("osmesa", _probe_osmesa)):
            why = probe()
            if why is None:
                chosen = name
                break
            reasons.append(f"{name}: {why}")
        if chosen is None:
            raise RenderUnavailable("no offscreen OpenGL on this machine (" + "; ".join(reasons) + ")",
                                    hint=PACKAGES_HINT)
        os.environ["PYOPENGL_PLATFORM"] = chosen
    _PLATFORM = chosen
    return chosen


def import_pyrender() -> Any:
    """``pyrender``, imported the safe way (platform chosen, numpy 2 alias, headless pyglet)."""
    choose_platform()
    os.environ.setdefault("PYGLET_HEADLESS", "1")
    if not hasattr(np, "infty"):
        np.infty = np.inf  # type: ignore[attr-defined]  # pyrender 0.1.45 still says np.infty
    try:
        import pyrender
    except Exception as e:  # pyglet, PyOpenGL or the GL library itself
        raise RenderUnavailable(f"pyrender cannot load: {e}", hint=PACKAGES_HINT) from e
    return pyrender


_SAMPLES = {"msaa": 4}


def set_antialiasing(samples: int) -> None:
    """Multisamples per pixel for frames drawn from now on (4: pyrender's default; 0: off, a third faster)."""
    if samples == _SAMPLES["msaa"]:
        return
    _SAMPLES["msaa"] = samples
    if _OFFSCREEN is not None:  # make the framebuffer again at the next frame
        _OFFSCREEN._platform.make_current()
        _OFFSCREEN._renderer._delete_main_framebuffer()


def _patch_multisampling() -> None:
    import pyrender.renderer as module
    from OpenGL import GL

    def storage(target: int, samples: int, fmt: int, width: int, height: int) -> None:
        GL.glRenderbufferStorageMultisample(target, _SAMPLES["msaa"], fmt, width, height)

    module.glRenderbufferStorageMultisample = storage  # pyrender star-imports GL: its global is the one used


def offscreen(width: int, height: int) -> Any:
    """This process's one ``pyrender.OffscreenRenderer``, resized to ``width`` x ``height``."""
    global _OFFSCREEN
    pyrender = import_pyrender()
    if _OFFSCREEN is None:
        try:
            _OFFSCREEN = pyrender.OffscreenRenderer(width, height)
        except Exception as e:
            raise RenderUnavailable(
                f"cannot create an offscreen OpenGL context ({os.environ.get('PYOPENGL_PLATFORM')}): {e or type(e).__name__}",
                hint=PACKAGES_HINT,
            ) from e
        _install_fast_paths(_OFFSCREEN)
        _patch_multisampling()
    _OFFSCREEN.viewport_width, _OFFSCREEN.viewport_height = width, height
    platform = _OFFSCREEN._platform
    if not platform.supports_framebuffers() and (platform.viewport_width, platform.viewport_height) != (width, height):
        # OSMesa draws into a client buffer of the context's size: give it a new buffer, keeping the
        # context (pyrender would make a new context, losing every shader and buffer)
        from OpenGL import arrays

        platform.viewport_width, platform.viewport_height = width, height
        platform._buffer = arrays.GLubyteArray.zeros((height, width, 4))
    return _OFFSCREEN


# ---- shaders --------------------------------------------------------------------

VERTEX_SHADER = """#version 330 core
layout(location = 0) in vec3 position;
#ifdef NORMAL_LOC
layout(location = NORMAL_LOC) in vec3 normal;
#endif
layout(location = INST_M_LOC) in mat4 inst_m;
uniform mat4 M;
uniform mat4 V;
uniform mat4 P;
out vec3 frag_position;
out vec3 frag_normal;
void main()
{
    // The bottom row of a capsule's instance matrix carries the half length of its cylinder
    // (in radii): hemispheres move apart along y by it.  Other shapes have (0, 0, 0, 1) there.
    mat4 m = inst_m;
    float half_length = m[1][3];
    m[0][3] = 0.0; m[1][3] = 0.0; m[2][3] = 0.0; m[3][3] = 1.0;
    vec3 p = position;
    p.y += sign(p.y) * half_length;
    mat4 W = M * m;
    vec4 world = W * vec4(p, 1.0);
    gl_Position = P * V * world;
    frag_position = world.xyz;
#ifdef NORMAL_LOC
    // every instance matrix is a rotation times a scale along its own axes, so the inverse
    // transpose is each column over its squared length: no per-vertex matrix inverse
    mat3 A = mat3(W);
    frag_normal = A[0] * (normal.x / max(dot(A[0], A[0]), 1e-12))
                + A[1] * (normal.y / max(dot(A[1], A[1]), 1e-12))
                + A[2] * (normal.z / max(dot(A[2], A[2]), 1e-12));
#else
    frag_normal = vec3(0.0, 1.0, 0.0);
#endif
}
"""

FRAGMENT_SHADER = """#version 330 core
struct Material {
    vec3 emissive_factor;
    vec4 base_color_factor;
    float metallic_factor;
    float roughness_factor;
};
struct DirectionalLight {
    vec3 color;
    float intensity;
    vec3 direction;
};
uniform Material material;
uniform DirectionalLight directional_lights[MAX_DIRECTIONAL_LIGHTS];
uniform int n_directional_lights;
uniform vec3 cam_pos;
uniform vec3 ambient_light;
in vec3 frag_position;
in vec3 frag_normal;
out vec4 frag_color;
const vec3 fog_colour = vec3(FOG_R, FOG_G, FOG_B);
void main()
{
    vec3 n = normalize(frag_normal);
    vec3 v = normalize(cam_pos - frag_position);
    vec3 base = material.base_color_factor.rgb;
    // sky from above, a darker bounce from below
    vec3 colour = base * ambient_light * (0.6 + 0.4 * n.y);
    for (int i = 0; i < n_directional_lights; i++) {
        vec3 l = -normalize(directional_lights[i].direction);
        vec3 light = directional_lights[i].color * directional_lights[i].intensity;
        float nl = max(dot(n, l), 0.0);
        vec3 h = normalize(l + v);
        float spec = pow(max(dot(n, h), 0.0), 40.0) * (1.0 - material.roughness_factor);
        colour += light * (base * nl + vec3(spec));
    }
    colour += material.emissive_factor;
    float d = length(cam_pos - frag_position);
    colour = mix(colour, fog_colour, clamp((d - FOG_NEAR) / (FOG_FAR - FOG_NEAR), 0.0, 0.85));
    frag_color = vec4(pow(clamp(colour, 0.0, 1.0), vec3(1.0 / 2.2)), 1.0);
}
"""

FOG = {"FOG_NEAR": "30.0", "FOG_FAR": "140.0"}


def _fog_defines() -> dict[str, str]:
    # the background is given in display (sRGB-ish) values; the shader mixes in linear light
    lin = [c ** 2.2 for c in BACKGROUND]
    return {**FOG, "FOG_R": f"{lin[0]:.4f}", "FOG_G": f"{lin[1]:.4f}", "FOG_B": f"{lin[2]:.4f}"}


def _install_fast_paths(renderer: Any) -> None:
    """Our shader cache and a colour-only framebuffer read on this renderer (see the module doc)."""
    from OpenGL import GL
    from pyrender.shader_program import ShaderProgram

    sources = {"mesh.vert": VERTEX_SHADER, "mesh.frag": FRAGMENT_SHADER}

    class _Program(ShaderProgram):  # type: ignore[misc]
        def _load(self, shader_filename: str) -> str:
            name = os.path.basename(shader_filename)
            if name not in sources:
                return super()._load(shader_filename)
            # pyrender's own preprocessing (#ifdef from the defines, then names to values), on our text
            text = re.sub(r"#ifdef\s+([a-zA-Z_]\w*)\s*$",
                          lambda m: "#if 1" if m.group(1) in self.defines else "#if 0", sources[name], flags=re.MULTILINE)
            for key, value in {**self.defines, **_fog_defines()}.items():
                text = text.replace(key, str(value))
            return text

    class _Cache:
        def __init__(self, shader_dir: str) -> None:
            self.shader_dir = shader_dir
            self._programs: dict[tuple, Any] = {}

        def get_program(self, vertex_shader: str, fragment_shader: str, geometry_shader: str | None = None,
                        defines: dict | None = None) -> Any:
            defines = dict(defines or {})
            # keyed without the context id: OSMesa gives a new one per draw (one context per process here)
            key = (vertex_shader, fragment_shader, geometry_shader, tuple(sorted(defines.items())))
            if key not in self._programs:
                paths = [os.path.join(self.shader_dir, s) if s else None for s in (vertex_shader, fragment_shader, geometry_shader)]
                self._programs[key] = _Program(paths[0], paths[1], paths[2], defines=defines)
            return self._programs[key]

        def clear(self) -> None:
            for p in self._programs.values():
                p.delete()
            self._programs = {}

    inner = renderer._renderer
    inner._program_cache = _Cache(inner._program_cache.shader_dir)

    def read_colour(self: Any, scene: Any, flags: int) -> tuple[np.ndarray, None]:
        width, height = self._main_fb_dims
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, self._main_fb_ms)
        GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, self._main_fb)
        GL.glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL.GL_COLOR_BUFFER_BIT, GL.GL_LINEAR)
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, self._main_fb)
        return _read_pixels(width, height), None

    inner._read_main_framebuffer = types.MethodType(read_colour, inner)
    original_order = inner._sorted_mesh_nodes

    def draw_order(self: Any, scene: Any) -> list:
        # pyrender sorts far to near by node origin, which is the same for all our instanced meshes,
        # so the order fell to set iteration: different per process (a few z-fighting pixels differed).
        order = getattr(scene, "stagefight_order", None)
        return order if order is not None else original_order(scene)

    inner._sorted_mesh_nodes = types.MethodType(draw_order, inner)


def _read_pixels(width: int, height: int) -> np.ndarray:
    from OpenGL import GL

    GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)
    buf = GL.glReadPixels(0, 0, width, height, GL.GL_RGB, GL.GL_UNSIGNED_BYTE)
    return np.frombuffer(buf, np.uint8).reshape(height, width, 3)[::-1]


# ---- the scene on the GPU --------------------------------------------------------


class GLScene:
    """One pyrender scene made from a ``SceneLayout``'s layers; ``render`` draws a frame."""

    def __init__(self, layers: list[Layer], width: int, height: int, *, yfov: float) -> None:
        self.pyrender = import_pyrender()
        pr = self.pyrender
        self.width, self.height = width, height
        self.renderer = offscreen(width, height)
        self.scene = _ordered_lights_scene(pr)(bg_color=[*BACKGROUND, 1.0], ambient_light=[0.42, 0.44, 0.5])
        shapes: dict[str, Shape] = {}
        self._dynamic: dict[str, Any] = {}
        nodes: list[tuple[int, int, Any]] = []
        for layer in layers:
            shape = shapes.setdefault(layer.shape, SHAPES[layer.shape]())
            colour = np.array([*layer.colour, 1.0])
            material = pr.MetallicRoughnessMaterial(
                baseColorFactor=colour, metallicFactor=0.0, roughnessFactor=0.55 if layer.shape.startswith("capsule") else 0.95,
                emissiveFactor=np.array(layer.colour) ** 2.2 * layer.glow,
            )
            prim = pr.Primitive(
                positions=shape.positions, normals=shape.normals,
                indices=shape.indices, material=material, mode=pr.constants.GLTF.TRIANGLES, poses=layer.poses,
            )
            nodes.append((draw_priority(layer.key), len(nodes), self.scene.add(pr.Mesh([prim], name=layer.key))))
            if layer.dynamic:
                self._dynamic[layer.key] = prim
        self.scene.stagefight_order = [n for _, _, n in sorted(nodes, key=lambda t: t[:2])]
        key = pr.DirectionalLight(color=[1.0, 0.97, 0.92], intensity=1.05)
        fill = pr.DirectionalLight(color=[0.75, 0.8, 1.0], intensity=0.3)
        self.scene.stagefight_lights = [self.scene.add(key, pose=_light_pose(np.array([-0.45, -0.8, -0.4]))),
                                        self.scene.add(fill, pose=_light_pose(np.array([0.6, -0.35, 0.7])))]
        self.camera = pr.PerspectiveCamera(yfov=yfov, aspectRatio=width / height, znear=0.25, zfar=400.0)
        self.camera_node = self.scene.add(self.camera, pose=np.eye(4))

    def render(self, camera_pose: np.ndarray, instances: dict[str, np.ndarray]) -> np.ndarray:
        """The frame as (height, width, 3) uint8 RGB, top row first."""
        from OpenGL import GL

        pr = self.pyrender
        r = self.renderer
        r._platform.make_current()
        inner = r._renderer
        inner.viewport_width, inner.viewport_height = self.width, self.height
        self.scene.set_pose(self.camera_node, camera_pose)
        uploaded = []
        for k, prim in self._dynamic.items():
            poses = instances.get(k)
            if poses is None:
                continue
            if len(poses) != len(prim.poses):
                raise ValueError(f"layer {k}: {len(poses)} instances, expected {len(prim.poses)}")
            prim.poses = poses
            if prim._in_context():
                uploaded.append(prim)
        flags = pr.RenderFlags.NONE
        offscreen_fb = r._platform.supports_framebuffers()
        if offscreen_fb:
            flags |= pr.RenderFlags.OFFSCREEN
        inner._update_context(self.scene, flags)
        for prim in uploaded:
            data = np.ascontiguousarray(np.transpose(prim.poses, (0, 2, 1)), dtype=np.float32)
            GL.glBindBuffer(GL.GL_ARRAY_BUFFER, prim._buffers[1])
            GL.glBufferSubData(GL.GL_ARRAY_BUFFER, 0, data.nbytes, data)
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, 0)
        out = inner._forward_pass(self.scene, flags)
        if offscreen_fb:
            colour = out[0]
        else:  # OSMesa draws into its own buffer
            colour = _read_pixels(self.width, self.height)
        return np.ascontiguousarray(colour)


@functools.lru_cache(maxsize=1)
def _ordered_lights_scene(pr: Any) -> type:
    """pyrender's Scene with its lights in the order they were added (``stagefight_lights``).

    pyrender's ``light_nodes`` is a union of sets of nodes hashed by identity, so the shader summed
    the key and the fill light in an order that changed from process to process, and the float sums
    differed in the last bit: a pixel one level apart here and there, which the video encoder then
    spread over the following frames (issue 16: identical runs gave different MP4s)."""

    class OrderedLights(pr.Scene):  # type: ignore[misc, name-defined]
        @property
        def light_nodes(self) -> Any:
            order = getattr(self, "stagefight_lights", None)
            return list(order) if order is not None else super().light_nodes

    return OrderedLights


DRAW_ORDER = ("body", "props", "reached", "ring", "shadows", "path", "grid-major", "grid", "floor")
"""Near things first (early depth rejection spares the floor behind them), then the floor's
overlays from the highest down, so an overlay wins a depth tie with what lies under it."""


def draw_priority(key: str) -> int:
    for i, prefix in enumerate(DRAW_ORDER):
        if key.startswith(prefix):
            return i
    return 0


def _light_pose(direction: np.ndarray) -> np.ndarray:
    """A light pose whose -Z axis points along ``direction``."""
    z = -direction / np.linalg.norm(direction)
    x = np.cross([0.0, 1.0, 0.0], z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2] = x, y, z
    return m
