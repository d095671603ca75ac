"""What the two learner nodes share: observation in, partial output out (stamped like the
observation), idempotent on a repeated stamp, weights saved at every trial end and on shutdown."""
import os

from std_srvs.srv import Trigger

from ..io import atomic_save
from . import topics
from .messages import ObservationReader, labelled, layout, load_npz, output_names, stamp_of
from .parameters import ParamError, SchemaNode


class LearnerNode(SchemaNode):
    output = None        # topic and label of the partial output
    weight_names = ()    # labels of the published weights

    def __init__(self, name, args, context=None):
        super().__init__(name, args, context)
        c = self.cfg[self.section]
        self.n_inputs = c["n_inputs"]
        self.path = c["weights_file"]
        saved = load_npz(self.path) if self.path and os.path.exists(self.path) else None
        try:
            self.learner = self.make_learner(saved)
        except ValueError as exc:
            raise ParamError(f"{self.cfg.source}: {exc}") from None
        if saved is not None:
            self.get_logger().info(f"weights loaded from {self.path}")
        self.out_pub = topics.publisher(self, self.output)
        self.w_pub = topics.publisher(self, self.output.replace("o_", "") + "_weights")
        self.reader = ObservationReader(self.n_inputs)
        self.adaptive = self.cfg["mixer"]["combination"] == "adaptive"
        self.out_layout = layout(output_names(self.output, self.adaptive))
        topics.subscription(self, "observation", self.on_observation, raw=True)
        self.last_key = None
        self.last_out = None
        self.create_service(Trigger, "~/save_weights", self.on_save_weights)
        self.follow_run_end()

    def on_save_weights(self, _req, resp):
        if not self.path:
            resp.success, resp.message = False, f"{self.section}.weights_file is empty: nowhere to save"
            return resp
        self.save()
        resp.success, resp.message = True, f"weights saved to {self.path}"
        return resp

    def on_observation(self, raw):
        """raw: the serialised observation (messages.ObservationReader)."""
        try:
            key, obs = self.reader.read(raw)
        except ValueError as exc:
            self.get_logger().error(f"malformed observation dropped: {exc}")
            return
        if key == self.last_key:
            # A re-sent observation: answer again, do not learn twice.
            if self.last_out is not None:
                self.out_pub.publish(self.last_out)
            return
        if not self.ready(obs, key, raw):
            return  # held until what the step needs has arrived (ready() resumes it)
        self.last_key = key
        o = self.learner.on_observation(obs)
        if obs.last:
            self.last_out = self.last_output(key, obs)
            if self.last_out is not None:
                self.out_pub.publish(self.last_out)
            self.save()
            self.w_pub.publish(labelled(stamp_of(key), self.weight_names, self.weights()))
            return
        self.last_out = self.output_bytes(key, o, obs)
        self.out_pub.publish(self.last_out)

    def ready(self, obs, key, raw):
        return True

    def output_bytes(self, key, o, obs):
        """The step's output, serialised (messages.Layout), stamped like its observation."""
        return self.out_layout.encode(key, (o, float(self.active(obs))))

    def last_output(self, key, obs):
        """The output for a trial's last observation (which needs no command), or None."""
        return None

    def retune(self):
        self.learner.retune(self.cfg)

    def save(self):
        if self.path:
            atomic_save(self.path, **self.state())

    def on_shutdown(self):
        self.save()
