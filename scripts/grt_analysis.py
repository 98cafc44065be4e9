"""The paper's analysis in numpy, with the same definitions as solver/analysis/interface.cpp and
solver/analysis/spectrum.cpp (docs/analysis.md), and the reading of a run's HDF5 file.

Used by figures.py and collapse.py: a file's /analysis group is read when it is the analysis of
the file's frames at the threshold asked for (as `grt-kokkos analyze run.h5` writes it),
otherwise everything is computed here from /fields/solid_fraction, so the figures work on any
output. A run's own /analysis is at the analysis cadence (analysis.interval_s), which is not the
frames' (output.frame_interval_s), so its rows cannot be drawn against the frames.
"""

import tomllib

import h5py
import numpy as np

DEFAULT_INTERFACE_THRESHOLD = 0.3
NO_STRUCTURE_RELATIVE_AMPLITUDE = 1e-12  # as grt::no_structure_relative_amplitude


def hamming(n):
    """The periodic Hamming window w_i = 0.54 - 0.46 cos(2 pi i / n), i = 0..n-1."""
    return 0.54 - 0.46 * np.cos(2.0 * np.pi * np.arange(n) / n)


def wave_numbers_per_m(n, dx_m):
    """k_m = m / (n dx) for m = 1..n//2 (1/m)."""
    return np.arange(1, n // 2 + 1) / (n * dx_m)


def line_power(lines):
    """S_m of every line along the last axis (n samples): mean removed, periodic Hamming
    window, one-sided |DFT|^2 / (n sum w^2), doubled except at Nyquist, bin m = 0 dropped."""
    lines = np.asarray(lines, dtype=float)
    n = lines.shape[-1]
    w = hamming(n)
    coefficients = np.fft.rfft((lines - lines.mean(axis=-1, keepdims=True)) * w, axis=-1)
    power = np.abs(coefficients[..., 1:]) ** 2 / (n * np.sum(w * w))
    one_sided = np.full(n // 2, 2.0)
    if n % 2 == 0:
        one_sided[-1] = 1.0
    return power * one_sided


def mean_line_spectrum(rho):
    """S-bar(k): the mean over rows (axis -2) of the spectra of the rows of rho (..., ny, nx)."""
    return line_power(rho).mean(axis=-2)


def interface_heights_m(rho, dy_m, threshold):
    """y(x) of rho (..., ny, nx): per column, from the row below the lid (the lid row is passed
    over, as grt::find_column_interface does), skip the dilute top layer to the first node with
    rho >= threshold, go on down to the first node with rho < threshold and interpolate
    linearly between it and the dense node above; no dense node: y = H; dense to the floor: y = 0."""
    rho = np.asarray(rho, dtype=float)
    ny = rho.shape[-2]
    rows = np.arange(ny).reshape((ny, 1))
    dense = rho >= threshold
    searched = rows <= max(ny - 2, 0)
    top_of_packing = np.where(dense & searched, rows, -1).max(axis=-2)
    below_packing = ~dense & (rows < top_of_packing[..., None, :])
    first_dilute = np.where(below_packing, rows, -1).max(axis=-2)
    j = np.clip(first_dilute, 0, ny - 2)
    below = np.take_along_axis(rho, j[..., None, :], axis=-2)[..., 0, :]
    above = np.take_along_axis(rho, np.minimum(j + 1, ny - 1)[..., None, :], axis=-2)[..., 0, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        crossing = (j + (threshold - below) / (above - below)) * dy_m
    heights = np.where(first_dilute < 0, 0.0, crossing)
    return np.where(top_of_packing < 0, (ny - 1) * dy_m, heights)


def spectrum_moments(k_per_m, power, amplitude_scale):
    """(<k>, sigma_k, peak k) over the last axis of power; NaN where the total power is at most
    (1e-12 * amplitude_scale)^2 ("no structure"). amplitude_scale: scalar or one per spectrum."""
    power = np.asarray(power, dtype=float)
    total = power.sum(axis=-1)
    structure = total > (NO_STRUCTURE_RELATIVE_AMPLITUDE * np.asarray(amplitude_scale)) ** 2
    safe_total = np.where(structure, total, 1.0)
    mean_k = (power * k_per_m).sum(axis=-1) / safe_total
    sigma_k = np.sqrt((power * (k_per_m - mean_k[..., None]) ** 2).sum(axis=-1) / safe_total)
    peak_k = k_per_m[np.argmax(power, axis=-1)]
    nan = np.full(np.shape(total), np.nan)
    return np.where(structure, mean_k, nan), np.where(structure, sigma_k, nan), np.where(structure, peak_k, nan)


class Run:
    """A run's HDF5 file: grid, times, grain diameter and the analysis, read from /analysis or
    computed from /fields/solid_fraction frame by frame."""

    def __init__(self, path, threshold=None):
        self.path = path
        with h5py.File(path, "r") as f:
            grid = f["grid"].attrs
            self.nx, self.ny = int(grid["nx"]), int(grid["ny"])
            self.dx_m, self.dy_m = float(grid["dx_m"]), float(grid["dy_m"])
            self.time_s = np.asarray(f["time"][...], dtype=float)
            self.grain_diameter_m = float(f.attrs["grain_diameter_m"])
            self.scene = _text(f.attrs.get("scene", ""))
            self.threshold = self._threshold(f, threshold)
            self.has_fields = "fields/solid_fraction" in f
            unusable = _why_analysis_is_not_of_the_frames(f, self.time_s, self.threshold)
            if unusable is None:
                self._read_analysis(f["analysis"])
            else:
                self._compute_analysis(f["fields/solid_fraction"], unusable)

    @property
    def width_m(self):
        return (self.nx - 1) * self.dx_m

    @property
    def height_m(self):
        return (self.ny - 1) * self.dy_m

    def solid_fraction(self, frame):
        with h5py.File(self.path, "r") as f:
            return np.asarray(f["fields/solid_fraction"][frame], dtype=float)

    def _threshold(self, f, requested):
        if requested is not None:
            return float(requested)
        if "analysis" in f and "interface_threshold" in f["analysis"].attrs:
            return float(f["analysis"].attrs["interface_threshold"])
        try:
            return float(tomllib.loads(self.scene)["analysis"]["interface_threshold"])
        except (tomllib.TOMLDecodeError, KeyError, TypeError, ValueError):
            return DEFAULT_INTERFACE_THRESHOLD

    def _read_analysis(self, a):
        self.analysis_source = "/analysis"
        self.interface_height_m = a["interface_height_m"][...]
        self.interface_spectrum = a["interface_spectrum"][...]
        self.k_per_m = a["k_per_m"][...]
        self.mean_k_per_m = a["mean_k_per_m"][...]
        self.sigma_k_per_m = a["sigma_k_per_m"][...]
        self.interface_peak_k_per_m = a["interface_peak_k_per_m"][...]

    def _compute_analysis(self, solid_fraction, reason):
        self.analysis_source = f"computed from /fields/solid_fraction ({reason})"
        self.k_per_m = wave_numbers_per_m(self.nx, self.dx_m)
        frames = solid_fraction.shape[0]
        self.interface_height_m = np.empty((frames, self.nx))
        mean_spectrum = np.empty((frames, self.nx // 2))
        field_scale = np.empty(frames)
        for t in range(frames):
            rho = np.asarray(solid_fraction[t], dtype=float)
            self.interface_height_m[t] = interface_heights_m(rho, self.dy_m, self.threshold)
            mean_spectrum[t] = mean_line_spectrum(rho)
            field_scale[t] = np.abs(rho).max()
        self.interface_spectrum = line_power(self.interface_height_m)
        self.mean_k_per_m, self.sigma_k_per_m, _ = spectrum_moments(self.k_per_m, mean_spectrum, field_scale)
        _, _, self.interface_peak_k_per_m = spectrum_moments(self.k_per_m, self.interface_spectrum, self.height_m)


def _why_analysis_is_not_of_the_frames(f, frame_time_s, threshold):
    """None if f's /analysis has one row per frame, at the frames' times, made at `threshold`;
    else why not."""
    if "analysis" not in f:
        return "the file has no /analysis"
    a = f["analysis"]
    if "time_s" not in a or not np.array_equal(a["time_s"][...], frame_time_s):
        return "/analysis is not at the frames' times; grt-kokkos analyze writes that"
    stored = a.attrs.get("interface_threshold")
    if stored is not None and float(stored) != threshold:
        return f"/analysis used the threshold {float(stored):g}, not {threshold:g}"
    return None


def _text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def onset_time_s(time_s, interface_height_m, amplitude_m):
    """The first time the interface's RMS deviation from its mean height, over the interior
    columns 1 .. nx - 2, reaches amplitude_m (fingers have formed), or NaN if it never does; the
    wall columns are left out as grt::onset_time_s does (docs/analysis.md, "Onset").
    interface_height_m: (times, nx), nx >= 3."""
    heights = np.asarray(interface_height_m, dtype=float)[:, 1:-1]
    rms = np.sqrt(np.mean((heights - heights.mean(axis=-1, keepdims=True)) ** 2, axis=-1))
    reached = np.nonzero(rms >= amplitude_m)[0]
    return float(time_s[reached[0]]) if reached.size else float("nan")


def solid_fraction_of_grains(position_m, diameter_m, nx, ny, dx_m, dy_m, mean_diameter_m):
    """rho at the nodes of an nx x ny grid from grain centres (N, 2) and diameters (N,): the
    "monolayer" conversion of the solver (DESIGN.md §1), sphere volume spread by bilinear
    weights over the four nodes of the grain's cell, over the node's control area (halved on
    walls, quartered in corners) times the mean diameter. For comparing runs on one grid."""
    x = np.clip(np.asarray(position_m[:, 0], dtype=float) / dx_m, 0.0, nx - 1.0)
    y = np.clip(np.asarray(position_m[:, 1], dtype=float) / dy_m, 0.0, ny - 1.0)
    column = np.minimum(x.astype(int), nx - 2)
    row = np.minimum(y.astype(int), ny - 2)
    fx, fy = x - column, y - row
    volume = np.pi * np.asarray(diameter_m, dtype=float) ** 3 / 6.0
    rho = np.zeros((ny, nx))
    for b, wy in ((0, 1.0 - fy), (1, fy)):
        for a, wx in ((0, 1.0 - fx), (1, fx)):
            np.add.at(rho, (row + b, column + a), wx * wy * volume)
    return rho / (control_areas_m2(nx, ny, dx_m, dy_m) * mean_diameter_m)


def control_areas_m2(nx, ny, dx_m, dy_m):
    """The nodes' control-volume areas (ny, nx), as grt::NodeGrid::control_area_m2: dx dy,
    halved on walls, quartered in corners."""
    area = np.full((ny, nx), dx_m * dy_m)
    area[[0, -1], :] *= 0.5
    area[:, [0, -1]] *= 0.5
    return area


def mean_k_of_field(rho, dx_m):
    """<k> and sigma_k of one rho field (ny, nx), as the solver computes them (docs/analysis.md)."""
    k_per_m = wave_numbers_per_m(rho.shape[-1], dx_m)
    mean_k, sigma_k, _ = spectrum_moments(k_per_m, mean_line_spectrum(rho), np.abs(rho).max())
    return float(mean_k), float(sigma_k)
