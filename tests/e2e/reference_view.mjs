// The reference view shared by tests/e2e/reference.test.mjs and scripts/bench/render.mjs:
// south of the centre of the Helsinki extract, looking north-north-east over the blocks.
export const REFERENCE_CAMERA = { lon: 24.9443, lat: 60.1626, height: 600, heading: 10, pitch: -35, fov: 45 };
export const REFERENCE_SIZE = { width: 512, height: 512 };
