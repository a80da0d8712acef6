// "fullscreen" passes: one triangle over the viewport (edge map, compose).
import { Pass } from './pass.js';
import { drawFullscreenTriangle } from './fullscreen_triangle.js';

export class FullscreenPass extends Pass {
  render(frame) {
    this.begin(frame);
    drawFullscreenTriangle(this.gl);
  }
}
