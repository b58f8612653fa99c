// Bundles src/main.js (and three.js) into ../src/oceanchat/web/static/dist/app.js.
//   node build.mjs          one build
//   node build.mjs --watch  rebuild on change (development)
import * as esbuild from "esbuild";
import { fileURLToPath } from "node:url";
import path from "node:path";

const here = path.dirname(fileURLToPath(import.meta.url));
const options = {
  entryPoints: [path.join(here, "src", "main.js")],
  outfile: path.join(here, "..", "src", "oceanchat", "web", "static", "dist", "app.js"),
  bundle: true,
  format: "iife",
  target: ["es2020"],
  minify: true,
  sourcemap: false,
  legalComments: "eof",
  logLevel: "info",
};

if (process.argv.includes("--watch")) {
  const ctx = await esbuild.context(options);
  await ctx.watch();
  console.log("watching web/src for changes ...");
} else {
  await esbuild.build(options);
}
