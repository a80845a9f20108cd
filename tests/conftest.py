"""What several test folders share: a headless Chromium for the pages the package and its docs site write."""

import os
import shutil

import pytest

FLAGS = (
    "--headless=new --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking "
    "--disable-component-update --disable-sync --window-size=1300,1000"
)


@pytest.fixture(scope="session")
def chromium():
    """A factory of drivers for Debian's headless chromium (``chromium(timeout=30)``). Skips where chromium or
    its driver is not installed, except under ``AEMADM_REQUIRE_BROWSER=1`` (``.ci/run``), where that fails."""
    binary = shutil.which("chromium") or shutil.which("chromium-browser")
    driver = shutil.which("chromedriver")
    if not (binary and driver):
        if os.environ.get("AEMADM_REQUIRE_BROWSER") == "1":
            raise RuntimeError("AEMADM_REQUIRE_BROWSER=1 but chromium / chromedriver are not installed")
        pytest.skip("Debian's chromium and chromium-driver are not installed")
    webdriver = pytest.importorskip("selenium.webdriver")

    def start(timeout: float = 30):
        options = webdriver.ChromeOptions()
        options.binary_location = binary
        for flag in FLAGS.split():
            options.add_argument(flag)
        options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
        browser = webdriver.Chrome(service=webdriver.ChromeService(driver), options=options)
        browser.set_page_load_timeout(timeout)  # a page that hangs fails its test instead of hanging the suite
        browser.set_script_timeout(timeout)
        return browser

    return start
