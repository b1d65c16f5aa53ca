// Writes the Stanford bunny of the npm package "bunny" as an OBJ in metres:
// uniformly scaled so that its longest side is 20 cm (LD09 fig. 1), resting
// on y = 0, centred on x = z = 0, y up. Usage: node bunny_to_obj.js PACKAGE_DIR
const path = require("path");
const bunny = require(path.resolve(process.argv[2]));
const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
for (const v of bunny.positions)
  for (let k = 0; k < 3; ++k) { lo[k] = Math.min(lo[k], v[k]); hi[k] = Math.max(hi[k], v[k]); }
const scale = 0.2 / Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
const offset = [-(lo[0] + hi[0]) / 2, -lo[1], -(lo[2] + hi[2]) / 2];
const out = [];
out.push("# The Stanford Bunny, Stanford 3D Scanning Repository (Greg Turk and Marc Levoy, 1994),");
out.push("# http://graphics.stanford.edu/data/3Dscanrep/ . Taken from the npm package \"bunny\" 1.0.1");
out.push("# (Mikola Lysenko, public domain) by scripts/make_bunny.sh; scaled to a longest side of 0.2 m,");
out.push(`# resting on y = 0, centred on x = z = 0. ${bunny.positions.length} vertices, ${bunny.cells.length} triangles, closed.`);
for (const v of bunny.positions)
  out.push("v " + v.map((c, k) => ((c + offset[k]) * scale).toFixed(6)).join(" "));
for (const c of bunny.cells) out.push("f " + c.map((i) => i + 1).join(" "));
process.stdout.write(out.join("\n") + "\n");
