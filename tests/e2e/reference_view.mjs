// The reference views shared by tests/e2e/reference.test.mjs and scripts/bench/render.mjs.
// The first is the benchmark's: south of the centre of the Helsinki extract, looking
// north-north-east over the blocks. The last looks back south, steeper, two tones.
export const REFERENCE_CAMERA = { lon: 24.9443, lat: 60.1626, height: 600, heading: 10, pitch: -35, fov: 45 };
export const REFERENCE_SIZE = { width: 512, height: 512 };
// Street level, 14 m up, looking north-north-east along the rail yard's west side: the
// façades of the nearest blocks at their finest level (windows, doors), farther ones as
// floor bands and plain walls (docs/rendering.md "Façades"); scripts/bench/facades.mjs's view.
export const FACADE_CAMERA = { lon: 24.9436, lat: 60.1640, height: 14, heading: 10, pitch: -4, fov: 55 };
export const REFERENCE_VIEWS = [
  { name: 'default-north', style: 'default', camera: REFERENCE_CAMERA, ...REFERENCE_SIZE },
  { name: 'strokes-north', style: 'strokes', camera: REFERENCE_CAMERA, ...REFERENCE_SIZE },
  // shadow volumes and soft ground shadows (the style's light), looking north
  { name: 'shadows-north', style: 'shadows', camera: REFERENCE_CAMERA, ...REFERENCE_SIZE },
  // the sun of a midsummer evening (time=: NREL SPA in JS and in C++), long shadows
  { name: 'hatched-north', style: 'hatched', camera: REFERENCE_CAMERA, ...REFERENCE_SIZE },
  { name: 'shadows-evening', style: 'shadows', camera: REFERENCE_CAMERA, time: '2026-06-21T20:15+03:00', ...REFERENCE_SIZE },
  // the shipped feature styles (docs/styling.md): thematic colour from the tiles' metadata
  { name: 'by-use-north', style: 'by-use', camera: REFERENCE_CAMERA, ...REFERENCE_SIZE },
  { name: 'landmarks-north', style: 'landmarks', camera: REFERENCE_CAMERA, ...REFERENCE_SIZE },
  { name: 'planning-north', style: 'planning', camera: REFERENCE_CAMERA, ...REFERENCE_SIZE },
  // ground features (docs/rendering.md "Ground features"): the rail yard, parks, the bay and
  // the streets with shadow volumes and soft ground shadows on them
  { name: 'ground-rails-shadows', style: 'shadows', camera: { lon: 24.937, lat: 60.1695, height: 380, heading: 25, pitch: -40, fov: 50 }, width: 480, height: 360 },
  // façade close-ups: the architectural look, and the default style's sketch
  { name: 'facades-architectural-street', style: 'architectural', camera: FACADE_CAMERA, width: 480, height: 360 },
  { name: 'facades-sketch-street', style: 'default', camera: FACADE_CAMERA, width: 480, height: 360 },
  // trees (docs/tile-format.md "Trees"): the instanced prototypes of the park north of the
  // centre, in tones with edges and their shadow volumes, among the buildings
  { name: 'trees-park', style: 'shadows', camera: { lon: 24.947, lat: 60.1704, height: 250, heading: 0, pitch: -35, fov: 50 }, width: 480, height: 360 },
  { name: 'two-tone-south', style: 'two-tone', camera: { lon: 24.9455, lat: 60.1775, height: 600, heading: 185, pitch: -50, fov: 50 }, width: 480, height: 360 },
];
