"""graspd_engine, the in-process descriptor engine: its matrices equal the server's
descriptor.compute bit for bit on the same cloud (DCH with both presets, SHOT), for any thread
count; bad input is refused with a ValueError that says what is wrong.

Environment: GRASPD_ENGINE_DIR (the folder with the built module), GRASPD_BINARY (graspd, for
the server path), GRASPD_SOURCE_DIR (the checkout: data/ and the Python client)."""

import os
import sys
import unittest

SOURCE = os.environ.get("GRASPD_SOURCE_DIR",
                        os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../.."))
sys.path.insert(0, os.environ.get("GRASPD_ENGINE_DIR", os.path.join(SOURCE, "build/core/python")))
sys.path.insert(0, os.path.join(SOURCE, "clients/python"))
sys.path.insert(0, os.path.join(SOURCE, "clients/python/tests"))
import numpy as np  # noqa: E402
import graspd_engine as engine  # noqa: E402
from graspd import Client  # noqa: E402
from live_server import SCALE, LiveServer  # noqa: E402

MILK = os.path.join(SOURCE, "data/clouds/milk.pcd")


class EngineAgainstServer(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.points, cls.normals = engine.read_cloud(MILK)
        cls.server = LiveServer()
        cls.client = Client(data_dir=cls.server.dir, timeout=120.0 * SCALE)
        # Sent without normals: the server estimates them as the module does.
        cls.object_id = cls.client.submit_cloud(cls.points)["id"]
        cls.indices = list(range(0, len(cls.points), 97))

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.server.stop()

    def server_matrix(self, **options):
        return self.client.descriptors(self.object_id, points=self.indices, **options)[0]

    def assert_bit_identical(self, ours, theirs):
        self.assertEqual(ours.shape, theirs.shape)
        self.assertEqual(ours.dtype, np.float32)
        self.assertEqual(ours.tobytes(), np.ascontiguousarray(theirs, dtype="<f4").tobytes())

    def test_dch_presets_equal_the_server(self):
        for preset, dim in (("schulz2017-grasp", 72), ("schulz2017-label", 32)):
            with self.subTest(preset=preset):
                ours, status = engine.descriptors(self.points, indices=self.indices, preset=preset,
                                                  angles_deg=[0, 45, 90])
                theirs = self.server_matrix(preset=preset, angles_deg=[0, 45, 90])
                self.assertEqual(ours.shape, (3 * len(self.indices), dim))
                self.assertEqual(len(status), ours.shape[0])
                self.assertGreater(status.count("ok"), 0.9 * len(status))
                self.assert_bit_identical(ours, theirs)

    def test_named_parameters_equal_the_server(self):
        options = dict(radius_m=0.02, band_count=6, band_shape="full_line")
        ours, _ = engine.descriptors(self.points, indices=self.indices, **options)
        theirs = self.server_matrix(**options)
        self.assertEqual(ours.shape[1], 6 * 9)
        self.assert_bit_identical(ours, theirs)

    def test_shot_equals_the_server(self):
        ours, _ = engine.descriptors(self.points, indices=self.indices[:20], method="shot",
                                     radius_m=0.03)
        theirs = self.client.descriptors(self.object_id, points=self.indices[:20], method="shot",
                                         radius_m=0.03)[0]
        self.assert_bit_identical(ours, theirs)


class EngineOnItsOwn(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.points, _ = engine.read_cloud(MILK)
        cls.normals = engine.estimate_normals(cls.points)

    def test_any_thread_count_gives_the_same_bits(self):
        one, _ = engine.descriptors(self.points, self.normals, threads=1, angles_deg=[0, 135])
        two, _ = engine.descriptors(self.points, self.normals, threads=2, angles_deg=[0, 135])
        self.assertEqual(one.shape, (2 * len(self.points), 72))
        self.assertEqual(one.tobytes(), two.tobytes())

    def test_given_normals_equal_estimated_ones(self):
        estimated, _ = engine.descriptors(self.points, indices=[5, 500])
        given, _ = engine.descriptors(self.points, self.normals, indices=[5, 500])
        self.assertEqual(estimated.tobytes(), given.tobytes())
        # Float64 input and a flat array are converted, not refused.
        flat, _ = engine.descriptors(self.points.astype(np.float64).ravel(),
                                     self.normals.ravel(), indices=[5, 500])
        self.assertEqual(flat.tobytes(), given.tobytes())

    def test_a_nan_normal_marks_its_point(self):
        normals = self.normals.copy()
        normals[7] = np.nan
        X, status = engine.descriptors(self.points, normals, indices=[7, 8])
        self.assertEqual(status[0], "invalid_normal")
        self.assertTrue(np.isnan(X[0]).all())
        self.assertEqual(status[1], "ok")

    def test_parameters_and_presets_are_listed(self):
        self.assertEqual(engine.presets(), ["schulz2017-grasp", "schulz2017-label"])
        rows = {row["name"]: row for row in engine.parameters()}
        self.assertEqual(rows["radius_m"]["default"], 0.03)
        self.assertEqual(rows["band_count"]["default"], 8)
        self.assertIs(rows["normalize_bands"]["default"], True)
        self.assertIn("full_line", rows["band_shape"]["choices"])
        self.assertEqual(engine.descriptor_length("dch", "schulz2017-label"), 32)
        self.assertEqual(engine.descriptor_length("shot"), 352)

    def test_bad_input_says_what_is_wrong(self):
        cases = [
            (dict(points=np.zeros((4, 2))), "n × 3"),
            (dict(points=self.points, indices=[len(self.points)]), "outside the cloud"),
            (dict(points=self.points, radus_m=0.02), "unknown parameter 'radus_m'"),
            (dict(points=self.points, radius_m=5.0), "radius_m must be in"),
            (dict(points=self.points, method="shot", band_count=4), "takes only radius_m"),
            (dict(points=self.points, method="sift"), "method must be"),
            (dict(points=self.points, preset="nope"), "nope"),
            (dict(points=self.points, normals=self.normals[:10]), "10 rows for"),
            (dict(points=self.points, normals=self.normals * 3), "non-unit"),
            (dict(points=self.points, angles_deg=[400]), "-360"),
            (dict(points=self.points, frame="effector", indices=[1]), "effector_axes"),
            (dict(points=self.points, indices=[1.5]), "whole numbers (got [1.5])"),
            (dict(points=self.points, band_count=[1, 2]), "band_count takes a number"),
            (dict(points=self.points, indices=[], angles_deg=[720]), "-360"),
        ]
        before = self.points.copy()
        for kwargs, message in cases:
            with self.subTest(message=message):
                points = kwargs.pop("points")
                with self.assertRaises(ValueError) as e:
                    engine.descriptors(points, **kwargs)
                self.assertIn(message, str(e.exception))
        self.assertEqual(before.tobytes(), self.points.tobytes())
        with self.assertRaises(ValueError) as e:
            engine.estimate_normals(np.array([[np.nan, 0, 0], [1, 1, 1], [0, 0, 1]]))
        self.assertIn("finite", str(e.exception))


if __name__ == "__main__":
    unittest.main()
