"""As Quanser's qvl.real_time (Quanser_Interactive_Labs_Resources python/qvl/real_time.py): the
signature of its start and stop (:16, :96, :128), the command line it returns, and its quiet
failures. On a platform it does not support it prints a line and returns None (:82-90; the copy in
Quanser's academic resources does so on x86_64 Linux, 0_libraries/python/qvl/real_time.py:64-66).
Otherwise it runs ``quarc_run`` with ``os.system`` and returns the command line without reading its
exit status (:92-94): a model file that is not there starts nothing, and the command comes back
all the same."""

import standin_world as W


class QLabsRealTime:
    def __init__(self):
        return

    def start_real_time_model(self, modelName, actorNumber=0, QLabsHostName="localhost",
                              RTModelHostName="localhost", uriPort=17001, userArguments=True,
                              additionalArguments=""):
        W.CALLS.append(("start_real_time_model", modelName, actorNumber, QLabsHostName, uriPort,
                        additionalArguments))
        if not W.RT_SUPPORTED:
            print("This machine is not supported for real-time model execution")
            return None
        # only a model named as a QLabs model is given -hostname and -devicenum (:34-36)
        qlabs_model = "workspace" in modelName.lower() or "spawn" in modelName.lower()
        W.run_model(modelName, actorNumber, QLabsHostName if qlabs_model else None,
                    additionalArguments)
        return (f"quarc_run -D -r -t tcpip://{RTModelHostName}:17000 {modelName}{W.MODEL_EXT} "
                f"-uri tcpip://localhost:{uriPort} -hostname {QLabsHostName} "
                f"-devicenum {actorNumber} {additionalArguments}")

    def terminate_real_time_model(self, modelName, RTModelHostName="localhost",
                                  additionalArguments=""):
        W.CALLS.append(("terminate_real_time_model", modelName))
        if not W.RT_SUPPORTED:
            print("This machine is not supported for real-time model execution")
            return None
        W.stop_model(modelName)
        return (f"quarc_run -q -Q -t tcpip://{RTModelHostName}:17000 {modelName}{W.MODEL_EXT} "
                f"{additionalArguments}")

    def terminate_all_real_time_models(self, RTModelHostName="localhost", additionalArguments=""):
        W.CALLS.append(("terminate_all_real_time_models",))
        if not W.RT_SUPPORTED:
            print("This machine is not supported for real-time model execution")
            return None
        for name in list(W.RUNNING):
            W.stop_model(name)
        return (f"quarc_run -q -Q -t tcpip://{RTModelHostName}:17000 *{W.MODEL_EXT} "
                f"{additionalArguments}")
