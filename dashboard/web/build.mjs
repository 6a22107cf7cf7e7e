// esbuild: src/main.ts (+ uPlot and its CSS) -> one app.js and app.css; index.html copied.
//   node build.mjs <src dir> <out dir>
import * as esbuild from "esbuild";
import { copyFileSync, mkdirSync } from "node:fs";
import { join } from "node:path";

const [src, out] = process.argv.slice(2);
if (!src || !out) {
  console.error("usage: node build.mjs <src dir> <out dir>");
  process.exit(2);
}
mkdirSync(out, { recursive: true });
await esbuild.build({
  entryPoints: { app: join(src, "main.ts") },
  bundle: true,
  minify: true,
  sourcemap: true,
  target: ["chrome100", "firefox100", "safari15"],
  format: "iife",
  outdir: out,
  logLevel: "warning",
  // The sources stay in the source tree; the packages are in the work dir (npm ci ran there).
  nodePaths: [join(process.cwd(), "node_modules")],
});
copyFileSync(join(src, "index.html"), join(out, "index.html"));
console.log(`dashboard page built into ${out}`);
