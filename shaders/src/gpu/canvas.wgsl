// Canvas shading of docs/rendering.md §3–§5: one invocation per pixel, linear sRGB out.
//
// The CPU reference is furrow_shaders::shade (f64). This mirrors it in f32; where a formula
// is rearranged it is the same function, written so that f32 neither overflows nor cancels
// (see layer_reflectance).

struct Params {
    cols: u32,
    rows: u32,          // rows of the whole image (for the border clamp)
    pigments: u32,
    bands: u32,
    row_base: u32,      // first image row this dispatch shades
    tile_rows: u32,     // rows this dispatch shades
    height_row0: u32,   // image row of the first row held in `height`
    _pad0: u32,
    dx: f32,
    dy: f32,
    phase_x: f32,       // fract(x0 / P): the weave phase of the left edge
    phase_y: f32,       // fract(y1 / P): the weave phase of the top edge
    light_x: f32,       // unit direction toward the light
    light_y: f32,
    light_z: f32,
    ambient: f32,
    wetness: f32,
    k1: f32,
    k2: f32,
    coverage_height: f32,
    specular_strength: f32,
    specular_exponent: f32,
    weave_period: f32,
    weave_amplitude: f32,
};

@group(0) @binding(0) var<uniform> params: Params;
// Paint thickness H (m), rows height_row0.. of the image, row-major.
@group(0) @binding(1) var<storage, read> height: array<f32>;
// Concentrations, pixel-major (pixel of this tile × pigments).
@group(0) @binding(2) var<storage, read> pigment: array<f32>;
// K_i(λ), S_i(λ) (1/m), pigment-major (pigment × bands).
@group(0) @binding(3) var<storage, read> absorption: array<f32>;
@group(0) @binding(4) var<storage, read> scattering: array<f32>;
// Ground reflectance R_g(λ).
@group(0) @binding(5) var<storage, read> ground: array<f32>;
// RGB weights W, 3 × bands, row-major.
@group(0) @binding(6) var<storage, read> weights: array<f32>;
// Linear RGB (alpha 1) of this tile's pixels, row-major.
@group(0) @binding(7) var<storage, read_write> out_rgb: array<vec4<f32>>;

const PI: f32 = 3.14159265358979;

// Finite-thickness Kubelka (§3), with the limits of furrow_shaders::pigment::km taken on the
// same branches. With x = S h the formula is multiplied through by x:
//   R = (x − R_g D) / ((S + K) h − R_g x + E),   E = β coth β = b coth β · x,
//   D = (a − b coth β) x,   β = b S h = h √(K (K + 2S)),
// which needs no division by S and stays finite as x → 0. For β > 0.05,
// D = S² h / (S + K + bS) − β (coth β − 1) keeps the masstone a − b = 1/(a + b) free of
// cancellation; for β ≤ 0.05 the series of β coth β replaces tanh.
fn layer_reflectance(k: f32, s: f32, h: f32, rg: f32) -> f32 {
    if (h <= 0.0 || (k <= 0.0 && s <= 0.0)) {
        return rg;
    }
    if (s < 1e-9 * max(k, 1.0)) {
        return rg * exp(-2.0 * k * h);
    }
    let bs = sqrt(k * (k + 2.0 * s));
    let beta = bs * h;
    let x = s * h;
    let ash = (s + k) * h;
    var e: f32;
    var d: f32;
    if (beta > 20.0) {
        e = beta;
        d = s * s * h / (s + k + bs);
    } else if (beta < 1e-4) {
        e = 1.0 + beta * beta / 3.0;
        d = ash - e;
    } else if (beta <= 0.05) {
        let b2 = beta * beta;
        e = 1.0 + b2 * (1.0 / 3.0 + b2 * (-1.0 / 45.0 + b2 * (2.0 / 945.0)));
        d = ash - e;
    } else {
        let t = exp(-2.0 * beta);
        let excess = 2.0 * beta * t / (1.0 - t);   // β (coth β − 1)
        e = beta + excess;
        d = s * s * h / (s + k + bs) - excess;
    }
    return (x - rg * d) / (ash - rg * x + e);
}

fn smoothstep_spec(e0: f32, e1: f32, v: f32) -> f32 {
    let t = clamp((v - e0) / (e1 - e0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

// §5, with the phases reduced to [0, 1) periods: u = 2π fx, v/2 = π fy.
fn weave(col: u32, row: u32) -> f32 {
    if (params.weave_amplitude == 0.0) {
        return 0.0;
    }
    let fx = fract(params.phase_x + (f32(col) + 0.5) * (params.dx / params.weave_period));
    let fy = fract(params.phase_y - (f32(row) + 0.5) * (params.dy / params.weave_period));
    let su = sin(2.0 * PI * fx);
    let along_y = 0.5 * (1.0 + su) * abs(cos(PI * fy));
    let along_x = 0.5 * (1.0 - su) * abs(sin(PI * fy));
    return params.weave_amplitude * max(along_y, along_x);
}

fn surface_z(col: u32, row: u32) -> f32 {
    return height[(row - params.height_row0) * params.cols + col] + weave(col, row);
}

@compute @workgroup_size(8, 8, 1)
fn shade(@builtin(global_invocation_id) gid: vec3<u32>) {
    let col = gid.x;
    let local_row = gid.y;
    if (col >= params.cols || local_row >= params.tile_rows) {
        return;
    }
    let row = params.row_base + local_row;
    let pixel = local_row * params.cols + col;
    let h = height[(row - params.height_row0) * params.cols + col];
    let n_bands = params.bands;
    let n_pig = params.pigments;

    // §3: body and surface, folded to linear RGB.
    let alpha = smoothstep_spec(0.0, params.coverage_height, h);
    let k1 = alpha * params.k1;
    let k2 = alpha * params.k2;
    var albedo = vec3<f32>(0.0);
    var white = vec3<f32>(0.0);
    for (var j = 0u; j < n_bands; j++) {
        var k = 0.0;
        var s = 0.0;
        for (var i = 0u; i < n_pig; i++) {
            let c = pigment[pixel * n_pig + i];
            k += c * absorption[i * n_bands + j];
            s += c * scattering[i * n_bands + j];
        }
        let r = layer_reflectance(k, s, h, ground[j]);
        let rho = (1.0 - k1) * (1.0 - k2) * r / (1.0 - k2 * r) + (1.0 - params.wetness) * k1;
        let w = vec3<f32>(weights[j], weights[n_bands + j], weights[2u * n_bands + j]);
        albedo += w * rho;
        white += w;
    }

    // §4: normal from central differences, one-sided at the border.
    let left = select(col - 1u, 0u, col == 0u);
    let right = min(col + 1u, params.cols - 1u);
    let up = select(row - 1u, 0u, row == 0u);
    let down = min(row + 1u, params.rows - 1u);
    var gx = 0.0;
    if (right > left) {
        gx = (surface_z(right, row) - surface_z(left, row)) / (f32(right - left) * params.dx);
    }
    var gy = 0.0;
    if (down > up) {
        gy = (surface_z(col, up) - surface_z(col, down)) / (f32(down - up) * params.dy);
    }
    let n = normalize(vec3<f32>(-gx, -gy, 1.0));
    let l = vec3<f32>(params.light_x, params.light_y, params.light_z);
    let d = 1.0 - (1.0 - params.ambient) * (1.0 - max(dot(n, l), 0.0) / l.z);

    let half_v = normalize(l + vec3<f32>(0.0, 0.0, 1.0));
    let n_dot_half = dot(n, half_v);
    let scale = params.wetness * alpha * params.specular_strength;
    var spec = 0.0;
    if (scale > 0.0 && n_dot_half > 0.0) {
        spec = scale * pow(n_dot_half, params.specular_exponent);
    }

    out_rgb[pixel] = vec4<f32>(albedo * d + spec * white, 1.0);
}
