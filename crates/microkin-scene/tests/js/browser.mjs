// Opens each HTML view named on the command line in headless Chromium (Debian's
// /usr/bin/chromium, or $CHROMIUM), waits for the viewer's first frames, checks that the
// canvas is not blank (at least 0.1 % of its pixels differ from the white background, with
// the overlays hidden) and that the console shows no error, and saves a screenshot of the
// whole page as OUT_DIR/NAME.png. Usage: node browser.mjs OUT_DIR FILE.html…
// Prints one JSON line per page; exits 1 when any check fails.
import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { basename, join, resolve } from "node:path";
import { pathToFileURL } from "node:url";
import { chromium } from "playwright-core";

const [outDir, ...pages] = process.argv.slice(2);
const profile = mkdtempSync(join(tmpdir(), "microkin-chromium-"));
const browser = await chromium.launchPersistentContext(profile, {
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  headless: true,
  viewport: { width: 960, height: 640 },
  args: [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--no-first-run",
    "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
  ],
});
let failed = false;
try {
  for (const file of pages) {
    const page = await browser.newPage();
    const errors = [];
    page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
    page.on("pageerror", (e) => errors.push(String(e)));
    page.on("request", (r) => {
      if (!r.url().startsWith("file:") && !r.url().startsWith("data:")) {
        errors.push(`network request: ${r.url()}`);
      }
    });
    await page.goto(pathToFileURL(resolve(file)).href);
    let frames = 0;
    try {
      await page.waitForFunction(() => (window.microkinFrames || 0) >= 3, null, { timeout: 30000 });
      frames = await page.evaluate(() => window.microkinFrames);
    } catch (e) {
      errors.push(`no frame drawn: ${e.message}`);
    }
    // The canvas alone: overlays hidden, the animation paused at its start.
    await page.evaluate(() => {
      for (const id of ["panel", "controls"]) document.getElementById(id).style.visibility = "hidden";
    });
    await page.waitForTimeout(200);
    const canvas = (await page.locator("#view").screenshot()).toString("base64");
    const inked = await page.evaluate(async (png) => {
      const image = new Image();
      image.src = `data:image/png;base64,${png}`;
      await image.decode();
      const c = document.createElement("canvas");
      c.width = image.width;
      c.height = image.height;
      const g = c.getContext("2d");
      g.drawImage(image, 0, 0);
      const data = g.getImageData(0, 0, c.width, c.height).data;
      let ink = 0;
      for (let i = 0; i < data.length; i += 4) {
        if (data[i] < 245 || data[i + 1] < 245 || data[i + 2] < 245) ink += 1;
      }
      return ink / (data.length / 4);
    }, canvas);
    await page.evaluate(() => {
      for (const id of ["panel", "controls"]) document.getElementById(id).style.visibility = "";
    });
    const shot = join(outDir, basename(file).replace(/\.html$/, ".png"));
    await page.screenshot({ path: shot });
    const ok = errors.length === 0 && frames >= 3 && inked >= 0.001;
    failed ||= !ok;
    console.log(JSON.stringify({ file, ok, frames, inked: Number(inked.toFixed(4)), errors, screenshot: shot }));
    await page.close();
  }
} finally {
  await browser.close();
  rmSync(profile, { recursive: true, force: true });
}
process.exit(failed ? 1 : 0);
