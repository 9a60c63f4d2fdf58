// Vignette, a step of the fused per-pixel pass (post/vignette.h). params[at]: mid point, feather,
// roundness, intensity; params[at + 1].rgb: the colour the corners blend toward.

// Distance from the centre, 1 at the corners: in the frame's own shape at roundness 0 (an
// ellipse through the corners), a circle in pixels at roundness 1.
float vignetteDistance(float2 uv, uint2 size, float roundness) {
    float2 q = uv * 2.0 - 1.0;
    float2 circle = float2(1.0, float(size.y) / float(size.x));  // equal pixel distances equal
    float2 scale = lerp(float2(1.0, 1.0), circle, roundness);
    return length(q * scale) / length(scale);
}

float3 vignette(float3 c, Pixel p, uint at) {
    float4 v = params[at];
    float d = vignetteDistance(p.uv, p.size, v.z);
    float t = smoothstep(0.0, 1.0, saturate((d - v.x) / v.y));
    return lerp(c, params[at + 1].rgb, v.w * t);
}
