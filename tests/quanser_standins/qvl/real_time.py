import re

import standin_world as W


class QLabsRealTime:
    def start_real_time_model(self, modelName, actorNumber=0, QLabsHostName="localhost",
                              RTModelHostName="localhost", uriPort=17001, userArguments=True,
                              additionalArguments=""):
        W.CALLS.append(("start_real_time_model", modelName, actorNumber, uriPort,
                        additionalArguments))
        port = int(re.search(r"-uri_hil tcpip://localhost:(\d+)", additionalArguments).group(1))
        W.serve(port, W.PlantModel(actorNumber, port))
        W.ACTORS[actorNumber]["hil"] = port
        return "quarc_run ..."

    def terminate_real_time_model(self, modelName, RTModelHostName="localhost",
                                  additionalArguments=""):
        W.CALLS.append(("terminate_real_time_model", modelName))
